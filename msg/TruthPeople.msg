# Simulator truth for the judge only: every simulated person (/sim/ground_truth/people).
std_msgs/Header header        # frame_id map
TruthPerson[] people
int32 target_index            # index into people of the target; -1 when the scenario has none
