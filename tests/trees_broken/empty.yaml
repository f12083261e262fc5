# expect: empty.yaml:1: empty tree file
