# expect: unknown_top.yaml:2: unknown top-level key 'rooot' (did you mean 'root'?)
rooot:
  success
