blocks: !include other.yaml
