# Shirase II in plate ice: the single scenario file of ramming_sim.
# Read by the sim node (--ros-args --params-file) and by `ramming-sim campaign`.
# Units are SI unless a name says otherwise; see docs/model.md for each choice.
# The modelling choices (ship.contact_width, ship.flank_crushing, ice.capacity_rate,
# ice.edge_capacity_coefficient, ice.plate_flexure, ice.cusp_coefficient, and the
# resolution of the plate's crushing, sim.ice_column_spacing) come from the model preset
# (`model:` below the node, or `--model`: paper, the default, or extended) unless set here.
/**/ramming_sim:
  ros__parameters:
    ship:
      length_waterline: 126.0      # m (Table 1)
      breadth: 28.0                # m (Table 1)
      design_draft: 9.2            # m (Table 1)
      depth: 16.0                  # m, keel to deck
      stem_angle_deg: 19.0         # deg from horizontal (Table 1)
      stem_knuckle_height: 3.0     # m above the waterline
      stern_run_length: 15.0       # m
      displacement: 2.0e+7         # kg (Table 1, about 20,000 t)
      kg: 8.5                      # m above keel
      pitch_radius_of_gyration: 31.5   # m, 0.25 L
      heave_damping_ratio: 0.1     # fraction of critical
      pitch_damping_ratio: 0.1     # fraction of critical
      resistance_coefficient: 1460.0   # N s^2/m^2 per m breadth: 1250 kN at 10.75 kt
      waterline_entrance_angle_deg: 30.0   # deg, half-angle of the bow waterlines at the stem
      flare_angle_deg: 15.0        # deg from vertical, bow sections: calibrated (docs/model.md)
      surge_added_mass: 0.0        # of the ship's mass (0 = none, as the paper; Lamb: 0.06)
      heave_added_mass: 0.0        # of the ship's mass (Lamb: 0.9)
      pitch_added_inertia: 0.0     # of the ship's pitch inertia (Lamb: 0.7)
    ice:
      thickness: 4.0               # m
      density: 916.0               # kg/m^3
      youngs_modulus: 3.0e+8      # Pa (Table 2)
      flexural_strength: 5.0e+5     # Pa (Table 2)
      compressive_strength: 7.0e+5  # Pa (Table 2)
      friction: 0.1                # ship-ice (Table 2)
      ice_friction: 0.1            # ice-ice: floe-floe, floe-plate (Table 2's one coefficient)
      restitution: 0.7             # (Table 2)
      drag_coefficient: 0.5        # Eq. 7
      cusp_speed_coefficient: -0.14   # s/m, C_v of the wedge's cusp (Su et al. 2010), extended model
      thickness_sd: 0.0            # m, random along-track variation (0 = uniform ice)
      thickness_correlation_length: 50.0   # m, of that variation
      thickness_seed: 0.0          # its seed
      snow_thickness: 0.0          # m, snow on the plate (0 = bare ice, as the paper)
      snow_density: 350.0          # kg/m^3
      snow_compressive_strength: 1.0e+5   # Pa
      wet_fraction: 0.0            # of the hull-ice contact wetted by melt water
      wet_friction: 0.05           # ship-ice friction where wet
      thickness_profile: ''        # CSV of the ice along the track ('' = none), read-only
    water:
      density: 1010.0              # kg/m^3
      gravity: 9.8                 # m/s^2
    sim:
      dt: 0.0005                   # s
      impulse_duration: 0.0005     # s
      initial_speed: 5.0           # m/s
      start_gap: 7.0               # m (contact 1.4 s after the start at 5 m/s)
      ram_time_limit: 120.0        # s
      ram_end_speed: 0.05          # m/s astern
      ram_end_duration: 1.0        # s
      ram_stuck_duration: 10.0     # s standing still (pinned by thrust) also ends a ram
      contact_tolerance: 0.01      # m
      floe_circle_spacing: 0.5     # m
      plate_window: 60.0           # m
      max_floes: 24
      floe_retire_distance: 150.0  # m
      real_time_factor: 1.0        # node only: 0 = as fast as possible
    publish_rate: 100.0            # Hz of simulated time
    publish_clock: true
    thrust_limit_ahead: 1.6e+6      # N, whole ship
    thrust_limit_astern: 1.2e+6     # N, whole ship
    thrust_cmd_timeout: 0.0        # s simulated without thrust_cmd -> zero thrust; 0 = hold
