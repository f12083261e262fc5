# expect: self_include.yaml:3: subtree include cycle: self_include.yaml → self_include.yaml
root:
  subtree: {file: self_include.yaml}
