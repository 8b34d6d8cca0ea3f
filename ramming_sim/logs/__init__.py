"""Logs of a run: rosbag2-layout MCAP bags, the ship-monitoring CSV and the report.

:mod:`.bag_writer` and :mod:`.bag_reader` are the bag format (shared by the
live recorder, the offline campaign and replay); :mod:`.monitoring` and
:mod:`.report` turn a bag into what Shirase II's monitoring system and the
paper's Table 3 show.
"""
