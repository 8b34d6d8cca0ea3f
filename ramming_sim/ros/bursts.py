"""Subscriptions that take their queue in bursts: the recorder's and the autopilot's.

rclpy's executor builds a wait set and a task for every message, which costs
more than what the recorder or the autopilot does with one. One message per
callback, the recorder fell minutes behind the sim at real-time factor 0 on a
loaded machine (and once stopped receiving, idle for 4 minutes without a
word), and the autopilot at factor 6 beside a second test worker lost 15 % of
odom (a 3.2 s hole ended a ram late) as its reader's history overflowed. So
each callback takes the executor's message and then up to ``burst - 1`` more
straight from the subscription's queue (issue 14, ``bench/bench_dds_soak.py``).
"""

#: messages of one topic taken per executor callback
BURST = 100


def subscribe_in_bursts(node, msg_type, topic, callback, qos, raw=False, burst=BURST):
    """``node``'s subscription calling ``callback(msg, info)`` for every message, in bursts.

    ``msg`` is the message object, or its serialized bytes with ``raw``;
    ``info`` rmw's message info (its ``source_timestamp``). The subscription.
    """
    def take(msg, info):
        callback(msg, info)
        for _ in range(burst - 1):
            with subscription.handle:
                taken = subscription.handle.take_message(msg_type, raw)
            if taken is None:
                return
            callback(*taken)

    subscription = node.create_subscription(msg_type, topic, take, qos, raw=raw)
    return subscription
