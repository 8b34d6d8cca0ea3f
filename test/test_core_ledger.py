"""The ram ledger: events and result quantities from samples, without a simulator."""

import math

from ramming_sim.core.ledger import EVENT_KINDS, RamLedger


def _feed(ledger, rows):
    for t, x, pitch, vx, plate, floe, failures in rows:
        ledger.update(t, x, pitch, vx, plate, floe, failures)


def test_events_follow_the_paper_narrative():
    ledger = RamLedger(start_time=10.0)
    _feed(ledger, [
        (10.5, -5.0, 0.0, 5.0, False, False, ()),
        (11.4, -1.0, 0.0, 5.1, True, False, ()),      # first contact
        (11.7, 0.5, 0.01, 5.0, True, False, (11.69,)),  # failure within the sample
        (11.8, 1.0, 0.01, 5.0, False, True, ()),      # floe on the hull
        (12.0, 2.0, 0.02, 5.0, False, True, ()),
        (16.4, 24.5, 0.03, 4.9, True, True, ()),      # the new edge
        (18.0, 27.0, 0.05, 0.5, True, False, ()),
        (20.0, 26.0, 0.02, -1.0, False, False, ()),
    ])
    events = ledger.close(21.0, 25.0)
    assert [e.kind for e in events] == ['first_contact', 'bending_failure', 'floe_hull_contact',
                                        'plate_contact', 'max_pitch', 'ram_end']
    assert [round(e.t_s, 2) for e in events] == [1.4, 1.69, 1.8, 6.4, 8.0, 11.0]
    assert ledger.arrival == 27.0 and ledger.floes_broken == 1
    assert ledger.impact_speed == 5.1 and ledger.max_pitch == 0.05
    assert set(e.kind for e in events) <= set(EVENT_KINDS)


def test_contact_that_never_fails_has_no_failure_events():
    ledger = RamLedger(start_time=0.0)
    _feed(ledger, [(1.0, 0.0, 0.0, 5.0, True, False, ()), (2.0, 1.0, 0.04, 2.0, True, False, ()),
                   (3.0, 0.5, 0.02, -0.5, False, False, ())])
    kinds = [e.kind for e in ledger.close(4.0, 0.0)]
    assert kinds == ['first_contact', 'max_pitch', 'ram_end']
    assert ledger.floes_broken == 0 and not math.isnan(ledger.impact_speed)
