#!/usr/bin/python3
"""Where the time goes along the perception chain of a running stack, and who uses the CPU.

    tools/demo_latency.py --duration 60 --out results/demo/latency.json   (while make demo runs)

Subscribes, without deserialising (rospy.AnyMsg: only the header's stamp is read), the colour
and depth images, the detector's detections, the identifier's people and the controller's
state, and records on receipt the age of each message: ROS time now (sim time under the
simulator) minus its header stamp. It also samples every ROS node's CPU time from /proc
(utime + stime of the process whose command line names the node) over the same window.
The probe's own subscriptions to the two image streams cost a copy each; --no-images leaves
them out.

Writes a JSON summary: per topic the count, rate and age percentiles (s); per node its CPU
share in % of one core; the load average before and after.
"""
import argparse
import json
import os
import struct
import sys
import time

import rospy

TOPICS = (('colour', '/camera/rgb/image_raw'), ('depth', '/camera/depth_registered/image_raw'),
          ('detections', '/person_detector/detections'), ('people', '/target_identifier/people'),
          ('state', '/follower_controller/state'))
IMAGE_KEYS = ('colour', 'depth')


def header_stamp_s(buff):
    """The stamp of a message that starts with a std_msgs/Header (seq, secs, nsecs)."""
    _seq, secs, nsecs = struct.unpack_from('<III', buff, 0)
    return secs + 1e-9 * nsecs


def percentiles(values, qs=(0.5, 0.9, 0.99)):
    ordered = sorted(values)
    if not ordered:
        return {}
    return {'p%d' % round(100 * q): ordered[min(len(ordered) - 1, int(q * len(ordered)))] for q in qs}


def node_processes():
    """{node name: pid} of the processes started by roslaunch (their command line has __name:=)."""
    found = {}
    for pid in os.listdir('/proc'):
        if not pid.isdigit():
            continue
        try:
            with open('/proc/%s/cmdline' % pid, 'rb') as f:
                args = f.read().split(b'\0')
        except OSError:
            continue
        for arg in args:
            if arg.startswith(b'__name:='):
                found[arg[len(b'__name:='):].decode()] = int(pid)
    return found


def cpu_seconds(pid):
    try:
        with open('/proc/%d/stat' % pid) as f:
            fields = f.read().rsplit(')', 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--duration', type=float, default=60.0, help='wall seconds to measure')
    parser.add_argument('--wait', type=float, default=0.0, help='wall seconds to wait before measuring')
    parser.add_argument('--out', default='', help='JSON file (default: print only)')
    parser.add_argument('--no-images', action='store_true', help='do not subscribe the image streams')
    args = parser.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    rospy.init_node('demo_latency', anonymous=True, disable_signals=True)
    time.sleep(args.wait)
    ages = {key: [] for key, _ in TOPICS}
    measuring = [False]

    def on_message(msg, key):
        if measuring[0]:
            ages[key].append(rospy.get_time() - header_stamp_s(msg._buff))

    for key, topic in TOPICS:
        if args.no_images and key in IMAGE_KEYS:
            continue
        rospy.Subscriber(topic, rospy.AnyMsg, on_message, callback_args=key, queue_size=1, buff_size=2 ** 24)
    load_before = open('/proc/loadavg').read().strip()
    pids = node_processes()
    cpu_before = {name: cpu_seconds(pid) for name, pid in pids.items()}
    wall_start, sim_start = time.monotonic(), rospy.get_time()
    measuring[0] = True
    time.sleep(args.duration)
    measuring[0] = False
    wall_s, sim_s = time.monotonic() - wall_start, rospy.get_time() - sim_start
    cpu = {}
    for name, pid in pids.items():
        after = cpu_seconds(pid)
        if after is not None and cpu_before[name] is not None:
            cpu[name] = round(100.0 * (after - cpu_before[name]) / wall_s, 1)
    summary = {
        'wall_s': round(wall_s, 1), 'sim_s': round(sim_s, 1),
        'load_before': load_before, 'load_after': open('/proc/loadavg').read().strip(),
        'cpu_percent_of_a_core': dict(sorted(cpu.items(), key=lambda kv: -kv[1])),
        'cpu_total_percent': round(sum(cpu.values()), 1),
        'age_on_receipt_s': {key: dict(count=len(v), rate_hz=round(len(v) / max(sim_s, 1e-9), 2),
                                       **{k: round(x, 3) for k, x in percentiles(v).items()})
                             for key, v in ages.items() if v},
    }
    text = json.dumps(summary, indent=2)
    print(text)
    if args.out:
        with open(args.out, 'w') as f:
            f.write(text + '\n')
    rospy.signal_shutdown('done')


if __name__ == '__main__':
    main()
