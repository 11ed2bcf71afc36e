items:
  - search:
      object: builtin:box
      hand: builtin:robotiq-2f-85
      load: {mass: 0.3}
      search: {candidates: 500, top_k: 3, seed: 4}
  - evaluate:
      contacts:
        - {position: [0.05, 0, 0], normal: [-1, 0, 0], mu: 0.5}
        - {position: [-0.05, 0, 0], normal: [1, 0, 0], mu: 0.5}
        - {position: [0, 0.05, 0], normal: [0, -1, 0], mu: 0.5}
      load: {force: [0, 0, -9.81], point: [0, 0, 0]}
