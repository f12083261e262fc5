# expect: duplicate_key.yaml:5: duplicate key 'arm' (first on line 4)
root:
  leave:
    arm: left
    arm: right
