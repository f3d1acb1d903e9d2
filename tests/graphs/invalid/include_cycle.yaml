extends: include_cycle.yaml
