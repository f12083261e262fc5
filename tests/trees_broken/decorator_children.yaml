# expect: decorator_children.yaml:4: inverter: unknown key 'children'
root:
  inverter:
    children: [success]
