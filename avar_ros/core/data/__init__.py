"""In-memory sequence type, readers of real formats, and the synthetic generator."""
