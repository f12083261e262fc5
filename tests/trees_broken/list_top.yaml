# expect: list_top.yaml:2: a tree file is a mapping with 'root'
- success
- failure
