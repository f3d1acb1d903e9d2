extends: load_folder.yaml
blocks:
  drive: {type: Constant}
