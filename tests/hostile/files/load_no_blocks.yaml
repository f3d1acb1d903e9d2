name: lonely
doc: a graph with a name and nothing else
