# expect: 4:8: curve: kind 'wobbly' does not match any of the expected tags
kind: pattern
id: wobbly_day
curve: {kind: wobbly, value: 1.0}
