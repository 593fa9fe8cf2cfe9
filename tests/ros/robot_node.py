"""A robot on ROS 1 driving a physio session (run under Debian's python3 with rospy).

It starts the session on /physio/command, counts every instructed set as done (one rep
short on even sets) on /physio/observation, answers every question in words on
/physio/answer, and prints what it saw as one JSON line when the session ends.
"""

import json
import sys
import threading
import time

import rospy
from std_msgs.msg import String

done = threading.Event()
seen = []


def wait_connected(pub, timeout=20.0):
    until = time.monotonic() + timeout
    while pub.get_num_connections() == 0 and time.monotonic() < until:
        time.sleep(0.05)
    if pub.get_num_connections() == 0:
        print("robot: nobody listens on " + pub.name, file=sys.stderr)
        sys.exit(2)


def main():
    rospy.init_node("physio_test_robot", anonymous=True, disable_signals=True)
    command = rospy.Publisher("/physio/command", String, queue_size=10)
    observation = rospy.Publisher("/physio/observation", String, queue_size=10)
    answer = rospy.Publisher("/physio/answer", String, queue_size=10)

    def on_message(msg):
        data = json.loads(msg.data)
        seen.append(data["type"])
        kind = data["type"]
        if kind == "instruction":
            reps = max(0, data["instructed_reps"] - (data["set"] % 2 == 0))
            observation.publish(String(json.dumps({"reps": reps, "set": data["set"]})))
        elif kind == "question":
            answer.publish(
                String(json.dumps({"text": "it was ok, a bit tiring", "set": data["set"]}))
            )
        elif kind == "end":
            done.set()

    for topic in ("instruction", "question", "end"):
        rospy.Subscriber("/physio/" + topic, String, on_message)
    for pub in (command, observation, answer):
        wait_connected(pub)
    command.publish(String(json.dumps({"type": "start"})))
    if not done.wait(timeout=float(sys.argv[1]) if len(sys.argv) > 1 else 120):
        print("robot: the session did not end in time", file=sys.stderr)
        return 1
    print(json.dumps({"seen": seen}))
    rospy.signal_shutdown("done")
    return 0


if __name__ == "__main__":
    sys.exit(main())
