# expect: unknown_type.yaml:4: unknown node type 'sequnce' (did you mean 'sequence'?)
doc: a typo in a composite
root:
  sequnce:
    children: [success]
