name: lonely
blocks: {}
