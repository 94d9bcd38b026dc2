name: radians
duration: 0.3
platform:
  base_angles_deg: [-0.17, 0.17, 1.92, 2.27, 4.01, 4.36]
  platform_angles_deg: [-0.87, 0.87, 1.22, 2.97, 3.32, 5.06]
