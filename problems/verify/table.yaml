# What `layout-opt verify --table results/verify` checks: every problem below against every layout
# below with the same N (paths relative to this file). Layouts that are not on a problem's mount are
# listed as such ("not on the mount" and why), not dropped.
problems:
  - ../paper-sphere-dual-12.yaml
  - ../paper-sphere-dual-12-model6.yaml
  - ../triaxial-12.yaml
  - single-tangent-6.yaml
  - single-tangent-9.yaml
  - single-tangent-12.yaml
  - single-tangent-12-r0707.yaml
  - triaxial-12-r0866.yaml
  - triaxial-18.yaml
layouts:
  - ../layouts/paper-spherical-12.yaml
  - ../layouts/chen-cube-6.yaml
  - ../layouts/zou-nine-a.yaml
  - ../layouts/zou-nine-b.yaml
  - ../layouts/wang-edges-12.yaml
  - ../layouts/tetra-triads-12.yaml
  - ../layouts/wang-tetra-triads-12.yaml
  - ../layouts/schopp-four-triads-12.yaml
  - ../layouts/octa-triads-18.yaml
  - layouts/square-triads-12.yaml
