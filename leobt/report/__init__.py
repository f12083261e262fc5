"""What a packing run leaves in its output folder: report.json, plots, an animation."""
