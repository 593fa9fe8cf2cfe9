# yaml-language-server: $schema=../../../../schemas/pattern.schema.json
kind: pattern
id: flat_70
title: Flat at 70%
curve: {kind: constant, value: 0.7}
