%YAML:1.0
---
names:
   - cam00
   - cam01
K_cam00: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1450., 0., 6.4370000000000005e+02, 0., 1450.,
       4.6719999999999999e+02, 0., 0., 1. ]
dist_cam00: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
H_cam00: 940
W_cam00: 1285
K_cam01: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1450., 0., 6.4370000000000005e+02, 0., 1450.,
       4.6719999999999999e+02, 0., 0., 1. ]
dist_cam01: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
H_cam01: 940
W_cam01: 1285
===
%YAML:1.0
---
names:
   - cam00
   - cam01
R_cam00: ]
T_cam00: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 1.1012389079945936e-01, -1.3470534837904005e-01,
       3.4066132451015254e+00 ]
R_cam01: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -1.8776743059485549e-16, -6.0379622310012793e-01,
       3.0830236006328882e+00 ]
Rot_cam01: !!opencv-matrix
   rows: 3
   cols:‡Ãı›  dt: d
   data: [ -1., 0., -1.218073261303029079945938e-00, -1.5946959771645061e-01,
       3.8190010917340222e+00 ]
