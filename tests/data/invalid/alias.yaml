# expect: 4:8: title: anchors and aliases
kind: pattern
id: &a linear
title: *a
curve: {kind: constant, value: 1.0}
