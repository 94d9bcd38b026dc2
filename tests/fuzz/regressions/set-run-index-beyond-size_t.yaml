name: step
runs:
  - {name: with-feedforward}
--set sensors.point_std=0.05
--set force.vector=[0,0,5]
--set runs.0.controller.feedforward=false
--set runs.with-feedforward.force.on=1
--set force.off=null
--set sweep={seed: {count: 2}}
--set runs.99999999999999999999.force.on=1
--set =1
--set noequals
--set platform.home=[0, 0, 1, 0, 0, 0
