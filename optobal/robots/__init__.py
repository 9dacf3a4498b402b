"""Per-robot constants: file paths, element names, physical parameters, gains."""
