# A realistic 6-UPS Gough-Stewart hexapod (a motion-simulator-sized design of ours), SI units.
# Base joints on a 0.50 m circle in pairs 24 deg apart; platform joints on a 0.30 m circle in pairs 84 deg apart.
# {B} at the base centre (z up); {m} at the platform's joint-circle centre, 0.85 m above {B} at home.
# Each base U has its base-fixed axis horizontal and tangent to the base circle.
pm_dynamics:
  ros__parameters:
    model: improved
    gravity: [0.0, 0.0, -9.81]
    platform:
      mass: 18.0
      com: [0.0, 0.0, 0.04]
      inertia: [0.45, 0.46, 0.82, 0.01, 0.0, 0.0]
    limbs:
      names: [leg1, leg2, leg3, leg4, leg5, leg6]
      leg1:
        type: UPS
        base_point: [0.4891, -0.1040, 0.0000]
        platform_point: [0.2229, -0.2007, 0.0000]
        base_axis: [0.2079, 0.9781, 0.0000]
        stroke: [0.70, 1.15]
        cylinder: {mass: 3.2, com_distance: 0.22, inertia: [0.045, 0.045, 0.0016, 0.0, 0.0, 0.0]}
        piston:   {mass: 1.6, com_distance: 0.25, inertia: [0.030, 0.030, 0.0004, 0.0, 0.0, 0.0]}
      leg2:
        type: UPS
        base_point: [0.4891, 0.1040, 0.0000]
        platform_point: [0.2229, 0.2007, 0.0000]
        base_axis: [-0.2079, 0.9781, 0.0000]
        stroke: [0.70, 1.15]
        cylinder: {mass: 3.2, com_distance: 0.22, inertia: [0.045, 0.045, 0.0016, 0.0, 0.0, 0.0]}
        piston:   {mass: 1.6, com_distance: 0.25, inertia: [0.030, 0.030, 0.0004, 0.0, 0.0, 0.0]}
      leg3:
        type: UPS
        base_point: [-0.1545, 0.4755, 0.0000]
        platform_point: [0.0624, 0.2934, 0.0000]
        base_axis: [-0.9511, -0.3090, 0.0000]
        stroke: [0.70, 1.15]
        cylinder: {mass: 3.2, com_distance: 0.22, inertia: [0.045, 0.045, 0.0016, 0.0, 0.0, 0.0]}
        piston:   {mass: 1.6, com_distance: 0.25, inertia: [0.030, 0.030, 0.0004, 0.0, 0.0, 0.0]}
      leg4:
        type: UPS
        base_point: [-0.3346, 0.3716, 0.0000]
        platform_point: [-0.2853, 0.0927, 0.0000]
        base_axis: [-0.7431, -0.6691, 0.0000]
        stroke: [0.70, 1.15]
        cylinder: {mass: 3.2, com_distance: 0.22, inertia: [0.045, 0.045, 0.0016, 0.0, 0.0, 0.0]}
        piston:   {mass: 1.6, com_distance: 0.25, inertia: [0.030, 0.030, 0.0004, 0.0, 0.0, 0.0]}
      leg5:
        type: UPS
        base_point: [-0.3346, -0.3716, 0.0000]
        platform_point: [-0.2853, -0.0927, 0.0000]
        base_axis: [0.7431, -0.6691, 0.0000]
        stroke: [0.70, 1.15]
        cylinder: {mass: 3.2, com_distance: 0.22, inertia: [0.045, 0.045, 0.0016, 0.0, 0.0, 0.0]}
        piston:   {mass: 1.6, com_distance: 0.25, inertia: [0.030, 0.030, 0.0004, 0.0, 0.0, 0.0]}
      leg6:
        type: UPS
        base_point: [-0.1545, -0.4755, 0.0000]
        platform_point: [0.0624, -0.2934, 0.0000]
        base_axis: [0.9511, -0.3090, 0.0000]
        stroke: [0.70, 1.15]
        cylinder: {mass: 3.2, com_distance: 0.22, inertia: [0.045, 0.045, 0.0016, 0.0, 0.0, 0.0]}
        piston:   {mass: 1.6, com_distance: 0.25, inertia: [0.030, 0.030, 0.0004, 0.0, 0.0, 0.0]}
