"""MULSA ("See, Hear, and Feel"): multisensory self-attention policies for packing and pouring."""
