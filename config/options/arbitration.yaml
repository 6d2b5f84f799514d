# Improved mode, option 2 alone (mode:=config/options/arbitration.yaml): bid-ordered arbitration.
arbitration: bid
