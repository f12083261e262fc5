# expect: python_tag.yaml:3: tag 'tag:yaml.org,2002:python/object/apply:os.system' is not allowed
root:
  success: !!python/object/apply:os.system ["echo pwned"]
