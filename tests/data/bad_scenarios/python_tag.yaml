# error: 2:7: unsupported YAML tag 'tag:yaml.org,2002:python/object/apply:os.system' (scenarios hold plain data only: remove the tag)
name: !!python/object/apply:os.system ["echo hacked"]
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
