"""The visual model: windows, window graphs, the graph network, training and serving."""
