// io layer: case files, outputs
