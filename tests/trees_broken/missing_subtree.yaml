# expect: missing_subtree.yaml:5: nowhere.yaml': no such file
root:
  sequence:
    children:
      - subtree: {file: parts/nowhere.yaml}
