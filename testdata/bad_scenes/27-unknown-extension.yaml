agents:
  - position: [0, 0]
