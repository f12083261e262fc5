# included by broken_subtree.yaml
root:
  sequence:
    children: [hoover]
