# Improved mode, option 1 alone: continuous trust (fades over 10 s after the 5 s contact timeout).
contact_fade: 10.0
