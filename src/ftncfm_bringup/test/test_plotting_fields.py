#!/usr/bin/env python3
"""Every rqt_plot field path of docs/plotting.md is a numeric column of a stamped message in
`rostopic echo -p` (plotting.test): the table is read from the document, one message of each
type is published latched, and rostopic's CSV header and row are checked."""
import csv
import io
import os
import re
import subprocess
import sys
import unittest

import genpy
import roslib.message
import rospy
import rostest

DOC = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'docs',
                   'plotting.md')


def documented_rows():
    text = open(DOC).read()
    table = text.split('<!-- plotting-table: begin -->')[1].split('<!-- plotting-table: end -->')[0]
    rows = []
    for line in table.strip().splitlines()[2:]:
        cells = [c.strip() for c in line.strip().strip('|').split('|')]
        rows.append((cells[1], cells[2], [f.strip() for f in cells[3].split(',')]))
    return rows


def filled(msg_class):
    """A message whose every array holds two entries, so `[0]` and `[1]` paths exist."""
    msg = msg_class()
    for name, slot_type in zip(msg.__slots__, msg._slot_types):
        if slot_type.endswith('[]'):
            base = slot_type[:-2]
            value = ['a', 'b'] if base == 'string' else [1, 2]
            if base.startswith('float'):
                value = [0.25, 0.5]
            setattr(msg, name, value)
    if hasattr(msg, 'header'):
        msg.header.stamp = genpy.Time(12, 5)
    return msg


def csv_column(path):
    """rqt_plot's `progress/done` or `share[0]` as rostopic echo -p's `field.progress.done` / `field.share0`."""
    return 'field.' + re.sub(r'\[(\d+)\]', r'\1', path).replace('/', '.')


class PlottingFields(unittest.TestCase):
    def test_documented_paths_are_numeric_columns_of_stamped_messages(self):
        rows = documented_rows()
        self.assertGreaterEqual(len(rows), 8, 'the table of docs/plotting.md was not found')
        publishers = []
        for index, (topic, msg_type, fields) in enumerate(rows):
            msg_class = roslib.message.get_message_class(msg_type)
            self.assertIsNotNone(msg_class, msg_type)
            test_topic = '/plotting_test/topic%d' % index
            pub = rospy.Publisher(test_topic, msg_class, queue_size=1, latch=True)
            pub.publish(filled(msg_class))
            publishers.append(pub)
            out = subprocess.run(['rostopic', 'echo', '-p', '-n', '1', test_topic],
                                 capture_output=True, text=True, timeout=30)
            self.assertEqual(out.returncode, 0, out.stderr)
            table = list(csv.reader(io.StringIO(out.stdout)))
            self.assertGreaterEqual(len(table), 2, '%s: no CSV row: %s' % (topic, out.stdout))
            header = [h.lstrip('%') for h in table[0]]
            values = dict(zip(header, table[1]))
            self.assertIn('field.header.stamp', values, '%s (%s) is not stamped' % (topic, msg_type))
            for field in fields:
                column = csv_column(field)
                self.assertIn(column, values, '%s: %s is not a field of %s' % (topic, field, msg_type))
                try:
                    float(values[column])
                except ValueError:
                    self.fail('%s/%s is not numeric: %r' % (topic, field, values[column]))


if __name__ == '__main__':
    rospy.init_node('test_plotting_fields')
    rostest.rosrun('ftncfm_bringup', 'plotting_fields', PlottingFields, sys.argv)
