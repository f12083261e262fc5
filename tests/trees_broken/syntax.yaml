# expect: syntax.yaml:5: YAML syntax error
root:
  sequence:
    children:
   - success
      - failure
