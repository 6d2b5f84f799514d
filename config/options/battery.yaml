# Improved mode, option 6 alone: battery level as a second trust reward (1.0 per trust period at full charge).
battery_reward: 1.0
