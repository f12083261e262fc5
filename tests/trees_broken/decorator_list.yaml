# expect: decorator_list.yaml:4: retry: 'child' is one node, not a list
root:
  retry:
    child: [success, failure]
