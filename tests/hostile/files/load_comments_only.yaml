# a graph file with nothing but comments
# blocks:
#   drive: {type: Constant}
