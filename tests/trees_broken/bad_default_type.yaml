# expect: bad_default_type.yaml:3: defaults: 'memory' must be boolean
defaults:
  memory: sometimes
root: success
