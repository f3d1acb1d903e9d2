extends: ../valid/loop.yaml
remove: [gian]
