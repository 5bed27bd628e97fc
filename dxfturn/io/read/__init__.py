"""Reading a DXF drawing: the document, the entity walk, routes, areas and obstacles."""
