"""The adapters to files: the DXF reader and writer (ezdxf), the preview (matplotlib),
the layer templates, and safe writes."""
