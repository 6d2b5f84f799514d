# Energy model and energy-aware allocation (swarm_main/world/energy.py). Off by default: the thesis's
# battery is config/simulator.yaml's percentage drain. Read by vehicle_simulator, bidding, execution and
# monitor; mode:=config/options/energy_model.yaml or energy.yaml switch it on (docs/energy.md).
energy_model: false       # true: the vehicle simulator drains a battery in J (below); a robot at 0 stops
                          # and goes silent (globalsync drops what it sends and what is sent to it)
energy_aware: false       # true (needs energy_model): bid filter, energy in the bid, coming home
# The vehicle: a REMUS-100-class AUV. ASSUMPTIONS, not checked at a source here: a 1 kWh Li-ion pack
# and an endurance of about 22 h at 3 kn (1.54 m/s) and 8 h at 5 kn (2.57 m/s), as recalled from the
# maker's brochure; P(v) = k v^3 + hotel fitted to those two points gives k ~ 6.0 and hotel ~ 23 W
# (45 W at 1.54 m/s, 125 W at 2.57 m/s). At the thesis's 0.5 m/s: 23.75 W, 47.5 J per metre.
capacity_wh: 1000.0       # Wh, full battery
drag_coefficient: 6.0     # W / (m/s)^3: propulsion power k v^3 (drag ~ v^2)
hotel_power: 23.0         # W: sensors, computer, modem idle; drawn at rest too
modem_j_per_byte: 0.008   # J per byte sent: ~1000 bit/J for 5 kbit/s modems (Frye et al., "An
                          # Acoustically-Linked Deep-Ocean Observatory"; 0.26 J per 32 B frame);
                          # charged from /channel/stats (bytes offered on a robot's links)
start_charge: 100.0       # percent of capacity_wh at the start: one number for every robot, or a
                          # mapping robot -> percent (robots not listed start full)
home_radius: 10.0         # m: a robot that runs out farther than this from BASE is stranded;
                          # a homing robot within it is home (and recharges at recharge_power)
energy_rate: 1.0          # Hz sim: /<robot>/energy (Wh left) and /scenario/energy (summary)
# --- energy-aware allocation (energy_aware: true)
energy_reserve: 1.0       # Wh a robot keeps on top of the way back to BASE
energy_estimate_error: 1.0  # multiplicative bias of a robot's own energy prediction (1 = exact
                            # model; 0.8 = predicts 20 % too little, 1.2 = 20 % too much)
recharge_power: 0.0       # W at BASE for a robot that came home (0 = no recharge, it stays home)
rejoin_charge: 90.0       # percent: a robot at home recharged to this rejoins the auctions
