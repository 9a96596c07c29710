# Controller file of the hexa gimbal (deploy/vehicles/hexa-gimbal.yaml). The format and every key
# are described in x500-gimbal.yaml; keys left out keep PX4's defaults, which the torque-authority
# scaling of the rate gains carries over to this vehicle.
control_mode: omni
acceleration:
  omni_xy_max_m_s2: 3.0
