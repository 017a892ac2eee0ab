- {foot: left, dx: 0.13, dy: 0}
- {foot: right, dx: 0.13}
- foot: left
  dy: 0.145
  dyaw: 0.1
