name: learn_escape
doc: >
  Learning a fast escape gait (the paper's second learning example): on level floor a predator
  attacks from behind every 40 s and chases the robot at 3.5 cm/s for 25 s, faster than every
  gait but the tripod (6.8 cm/s; the tetrapod walks 2.7 cm/s). The rear infra-red sensor sees it
  coming; close behind (within 0.2 m of the sensor) it hurts.
predators:
  - {time: 10.0, duration: 25.0, bearing_deg: 180, distance: 0.5, speed: 0.035, reach: 0.25}
  - {time: 50.0, duration: 25.0, bearing_deg: 180, distance: 0.5, speed: 0.035, reach: 0.25}
  - {time: 90.0, duration: 25.0, bearing_deg: 180, distance: 0.5, speed: 0.035, reach: 0.25}
  - {time: 130.0, duration: 25.0, bearing_deg: 180, distance: 0.5, speed: 0.035, reach: 0.25}
  - {time: 170.0, duration: 25.0, bearing_deg: 180, distance: 0.5, speed: 0.035, reach: 0.25}
  - {time: 210.0, duration: 25.0, bearing_deg: 180, distance: 0.5, speed: 0.035, reach: 0.25}
  - {time: 250.0, duration: 25.0, bearing_deg: 180, distance: 0.5, speed: 0.035, reach: 0.25}
  - {time: 290.0, duration: 25.0, bearing_deg: 180, distance: 0.5, speed: 0.035, reach: 0.25}
