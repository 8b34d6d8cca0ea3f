"""The log time of unstamped messages: the simulated time when they were published."""

from ramming_sim.logs.publication_time import PublicationTime

MS = 1_000_000


def test_messages_arriving_before_their_odom_get_the_odom_published_before_them():
    """Per period the sim publishes odom then thrust; the recorder sees any order."""
    times = PublicationTime()
    released = []
    # sources (wall ns at publication): odom k at 10k, thrust k at 10k + 3
    released += times.unstamped(3, 'thrust0', wall=0)
    released += times.unstamped(13, 'thrust1', wall=0)
    assert released == []                       # no later odom seen yet
    released += times.time_base(0, 0, wall=0)
    released += times.time_base(10, 10 * MS, wall=0)
    assert released == [('thrust0', 0)]        # thrust1 could still be followed by odom 1
    released += times.time_base(20, 20 * MS, wall=0)
    assert released == [('thrust0', 0), ('thrust1', 10 * MS)]


def test_a_message_published_before_the_first_odom_gets_the_first_odom_time():
    times = PublicationTime()
    assert times.unstamped(5, 'phase', wall=0) == []
    assert times.time_base(100, 7 * MS, wall=0) == [('phase', 7 * MS)]


def test_held_messages_go_after_the_hold_with_the_newest_time_known():
    """A paused sim publishes no odom: the message is not held for ever."""
    times = PublicationTime(hold_ns=1000)
    times.time_base(10, 4 * MS, wall=0)
    assert times.unstamped(50, 'thrust_cmd', wall=100) == []
    assert times.expire(wall=500) == []
    assert times.expire(wall=1100) == [('thrust_cmd', 4 * MS)]


def test_flush_releases_everything_in_arrival_order():
    times = PublicationTime()
    times.time_base(10, 1 * MS, wall=0)
    times.unstamped(11, 'a', wall=0)
    times.unstamped(12, 'b', wall=0)
    assert times.flush() == [('a', 1 * MS), ('b', 1 * MS)]
    assert times.flush() == []


def test_odom_samples_that_arrived_first_still_date_messages_that_arrive_later():
    """The odom reader may run ahead of the others by many periods."""
    times = PublicationTime(hold_ns=1000)
    for k in range(50):
        times.time_base(10 * k, k * MS, wall=0)
    assert times.unstamped(10 * 7 + 3, 'thrust7', wall=10) == [('thrust7', 7 * MS)]


def test_odom_samples_are_forgotten_after_the_hold_once_no_message_needs_them():
    times = PublicationTime(hold_ns=1000)
    for k in range(1000):
        times.time_base(10 * k, k * MS, wall=k)
    times.expire(wall=5000)
    assert times.unstamped(3, 'late', wall=5000) == [('late', 999 * MS)]
    assert times.unstamped(10 * 999 + 1, 'x', wall=5000) == []
    assert times.time_base(10 * 1000, 1000 * MS, wall=5000) == [('x', 999 * MS)]
