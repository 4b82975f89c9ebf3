"""The canvas: the scene and its items, the view, plate layout and focus, and what is drawn
over the image (pending carried boxes, the projected end effector)."""
