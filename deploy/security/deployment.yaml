# trackpilot's secured deployment: who runs where, read by `tp-keys init KEYSTORE --deployment
# deploy/security/deployment.yaml`. Each entry is one identity (one enclave, one certificate):
# a role name (common/bus/topic_table.hpp, role::k*) or {name, role} for a second instance of a
# role. What each role may write and read comes from the topic table, not from here.
name: trackpilot
# The vehicle's own domain (deploy/hosts/*/host.env TP_DOMAIN): no simulation role (plant,
# camera, replay) may join it, and the simulated drive topics may not be written on it.
production_domains: "0"
# Simulated, bench and replayed runs (the tests use these): everything may run here.
simulation_domains: "1-232"
validity_days: 365
ca_validity_days: 3650
hosts:
  vehicle:
    - motor_io
    - fusion
    - guidance
    - control
    - {name: control_standby, role: control}
    - vision
    # bench only (TP_CLOCK=bus with trackpilot-plant.service): simulation domains
    - plant
    - camera
  surface:
    - station
    - recorder
    - replay
  # monitoring tools on an operator laptop (tp-station monitor, Fast DDS Monitor, tshark
  # decodes nothing of the encrypted payloads): reads status, navigation and health only
  observer:
    - {name: laptop, role: observer}
