blocks: !graph {drive: {type: Constant}}
