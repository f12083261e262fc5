# expect: bad_choice.yaml:4: 'arm' must be one of active|assistant|left|right, got 'lefty' (did you mean 'left'?)
root:
  leave:
    arm: lefty
