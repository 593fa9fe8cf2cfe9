# yaml-language-server: $schema=../../../../schemas/pattern.schema.json
kind: pattern
id: flat_120
title: Flat at 120%
curve: {kind: constant, value: 1.2}
