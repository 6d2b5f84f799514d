# Energy (docs/energy.md): the long mission on Test 2's channel with small batteries. Rows: the
# faithful mode (the thesis's percentage drain), the improved preset, the preset with the energy
# model (config/options/energy_model.yaml), with energy-aware allocation (config/options/energy.yaml),
# and energy-aware with the robots' own energy prediction 20 % low and 20 % high.
# -> OUT/<point>/test2/seed<N>/, OUT/summary.md. Format: docs/sweeps.md.
description: Energy model and energy-aware allocation on the long mission (Test 2, 0.6 % of a 1 kWh pack).
tests: [test2]
seeds: 0-9
metrics: [energy_stranded, energy_stranded_any, energy_per_task, energy_released]
defaults:
  agents: 3
  mission: config/missions/long.yaml
  time_limit: 3000
  set:
    /vehicle_simulator/start_charge: 0.6        # percent of 1 kWh: 6 Wh, ~250 s short of the mission
    /vehicle_simulator/recharge_power: 200.0    # W at BASE for a robot that came home
    /*/bidding/recharge_power: 200.0
    /*/bidding/rejoin_charge: 1.0               # percent: rejoin at 10 Wh
points:
  faithful: {mode: faithful}
  improved: {mode: improved}
  energy_model: {mode: config/options/energy_model.yaml}
  energy_aware: {mode: config/options/energy.yaml}
  aware_err_low: {mode: config/options/energy.yaml, set: {/*/bidding/energy_estimate_error: 0.8}}
  aware_err_high: {mode: config/options/energy.yaml, set: {/*/bidding/energy_estimate_error: 1.2}}
  # where the estimate error breaks it: a larger error, and no reserve
  aware_err_half: {mode: config/options/energy.yaml, set: {/*/bidding/energy_estimate_error: 0.5}}
  aware_no_reserve: {mode: config/options/energy.yaml, set: {/*/bidding/energy_reserve: 0.0}}
  aware_err_low_no_reserve: {mode: config/options/energy.yaml, set: {/*/bidding/energy_reserve: 0.0,
                                                                    /*/bidding/energy_estimate_error: 0.8}}
  # a smaller battery: 0.5 % (5 Wh)
  energy_model_5wh: {mode: config/options/energy_model.yaml, set: {/vehicle_simulator/start_charge: 0.5}}
  energy_aware_5wh: {mode: config/options/energy.yaml, set: {/vehicle_simulator/start_charge: 0.5}}
  aware_err_low_5wh: {mode: config/options/energy.yaml, set: {/vehicle_simulator/start_charge: 0.5,
                                                             /*/bidding/energy_estimate_error: 0.8}}
  aware_err_high_5wh: {mode: config/options/energy.yaml, set: {/vehicle_simulator/start_charge: 0.5,
                                                              /*/bidding/energy_estimate_error: 1.2}}
