clearance: 0.004
obstacles:
  - name: table
    plane: {normal: [0, 0, 1], point: [0, 0, 0.7]}
  - name: post
    cylinder: {radius: 0.02, height: 0.3}
    pose: {position: [0.3, 0.1, 0.85], quaternion: [0, 0, 0, 1]}
  - name: ball
    sphere: {radius: 0.03}
  - name: seen
    points: {points: [[0.1, 0.0, 0.72], [0.11, 0.0, 0.72], [0.12, 0.01, 0.73]], voxel: 0.01}
