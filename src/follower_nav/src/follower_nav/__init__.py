"""follower_nav: map server, costmap, planners, localization and a move_base-compatible action server."""
