# expect: 5:8: curve.end: required field 'end' is missing
kind: pattern
id: half_line
title: A line with no end
curve: {kind: linear, start: 1.0}
