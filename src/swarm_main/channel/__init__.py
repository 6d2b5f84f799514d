"""The acoustic channel and its wire format: the thesis's link model (``model``), the compact codec
(``codec``), authenticated frames (``auth``) and the frame pipeline globalsync runs (``wire``)."""
