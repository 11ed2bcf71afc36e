openapi: 3.1.0
info:
  title: graspd
  version: 0.1.0
  summary: Grasp evaluation for multifingered grippers (Kumar & Waldron force distribution).
  description: |
    Every request and response body is JSON unless stated. Every error is an RFC 9457
    `application/problem+json` document (`Problem`) whose `pointer` is the RFC 6901 JSON
    pointer of the offending field (`""` for the whole request). Units are SI: metres,
    newtons, newton-metres, kilograms. No number in a response is NaN or infinite: an
    undefined value is `null`.

    When the service is started with a token (`GRASPD_TOKEN`), every route except
    `/healthz`, `/readyz` and the viewer's page and assets (`/viewer`) needs
    `Authorization: Bearer <token>`.
  license:
    name: MIT OR Apache-2.0
servers:
  - url: http://127.0.0.1:8080
security:
  - {}
  - bearer: []
paths:
  /v1/evaluate:
    post:
      operationId: evaluate
      summary: Compute every finger's force for one contact set and load.
      description: |
        Kumar & Waldron's sub-optimal force distribution: equilibrating forces (step A,
        Method I or II) plus interaction forces (step B) that make every finger hold by
        friction at its design mu (`mu / safety`). With `object`, the given contact
        positions are projected onto that object's surface and its true normals are used.
        With `optimal: true`, the paper's LP and the SOCP over true friction cones are
        solved too.

        Second form, told apart by its `poses` field: a hand and grasp poses proposed by
        the caller (as MoveIt's grasp filter takes them). Each pose gets a `status`:
        `ok`, `collision` (with the object or a keep-out), `aperture`, `force_limit`,
        `slips`, `infeasible` or `reach`, with a `reason`. A parallel jaw is closed at
        its pose: its pads stop where they meet the object on the TCP's X axis; a
        multi-finger pose carries its fingertip `contacts`.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              oneOf:
                - { $ref: '#/components/schemas/EvaluateRequest' }
                - { $ref: '#/components/schemas/PoseEvaluateRequest' }
            examples:
              example_a:
                summary: Kumar & Waldron's Example (a), with the quality measures.
                value:
                  contacts:
                    - { position: [0.021650635094610966, -0.0125, 0.0], normal: [0.8660254037844386, -0.5, 0.0], mu: 0.25 }
                    - { position: [-0.021650635094610966, -0.0125, 0.0], normal: [-0.8660254037844386, -0.5, 0.0], mu: 0.25 }
                    - { position: [0.0, 0.025, 0.0], normal: [0.0, 1.0, 0.0], mu: 0.25 }
                  load: { force: [0, 0, 10], point: [0, 0, 0], couple: [0, 0, 1] }
                  optimal: true
                  quality: true
              projected:
                summary: Two contacts projected onto the built-in box.
                value:
                  contacts:
                    - { position: [0.05, 0.0, 0.0], mu: 0.5 }
                    - { position: [-0.05, 0.0, 0.0], mu: 0.5 }
                  load: { force: [0, 0, 1] }
                  object: 'builtin:box'
              poses:
                summary: One parallel-jaw pose on the built-in box.
                value:
                  object: 'builtin:box'
                  hand: 'builtin:robotiq-2f-85'
                  poses:
                    - { position: [0.0, 0.0, 0.0], quaternion: [0, 0, 0, 1] }
      responses:
        '200':
          description: The force distribution (its `status` says whether it is usable), or one verdict per pose.
          content:
            application/json:
              schema:
                oneOf:
                  - { $ref: '#/components/schemas/EvaluateResponse' }
                  - { $ref: '#/components/schemas/PoseEvaluateResponse' }
            model/gltf-binary:
              description: With `Accept` ranking `model/gltf-binary` above JSON, the answer's scene (glTF 2.0 binary; README "Scenes" gives its layout and colours).
              schema: { type: string, format: binary }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '429': { $ref: '#/components/responses/TooManyRequests' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/search:
    post:
      operationId: search
      summary: Find ranked grasps (contact sets and forces) on an object under a load.
      description: |
        With `hand.gripper` (a hand model), every grasp also carries a hand pose in the
        planning frame (`pose_frame`): `pose` (`T_frame_tcp` for a parallel jaw,
        `T_frame_palm` for a multi-finger hand: position, quaternion x y z w, 4x4
        matrix), `approach` (+Z), `closing` (+X), `width`, `pre_grasp_approach`,
        `post_grasp_retreat`, `efforts` and a `moveit` block shaped like
        `moveit_msgs/Grasp`. Candidates whose hand would collide, cannot open or
        close to the contacts, or miss the `filters` are rejected and counted.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/SearchRequest' }
            examples:
              bare:
                summary: Three-finger grasps on the built-in box.
                value: { object: 'builtin:box', search: { candidates: 500, top_k: 3 } }
              gripper:
                summary: A parallel jaw's grasps with hand poses.
                value: { object: 'builtin:can', hand: { gripper: 'builtin:robotiq-2f-85' }, search: { candidates: 500, top_k: 3 } }
      responses:
        '200':
          description: Ranked grasps with their scores, and statistics of the search.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SearchResponse' }
            model/gltf-binary:
              description: With `Accept` ranking `model/gltf-binary` above JSON, the answer's scene (glTF 2.0 binary; README "Scenes" gives its layout and colours).
              schema: { type: string, format: binary }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '429': { $ref: '#/components/responses/TooManyRequests' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/objects:
    post:
      operationId: objects_create
      summary: Upload a mesh (raw body) or a URDF bundle (multipart).
      description: |
        `format=stl|obj|ply|dae|glb|gltf`: the request body is the raw mesh file
        (`Content-Type: application/octet-stream`, `model/*` or `text/plain`; also
        `application/json` for a `.gltf`). COLLADA (`.dae`) applies its `<unit meter>` and
        node transforms; glTF is in metres and applies node transforms. `units` applies to
        STL, OBJ, PLY and a COLLADA file without `<unit>`; for a file that declares its unit,
        a `units` other than the default `m` must name the same one (else 422
        `units_conflict`). A `.gltf` sent alone must embed its buffers
        (`data:` URIs); a `.gltf` with its `.bin` files is sent like a URDF bundle
        (`multipart/form-data`, exactly one part ending in `.gltf`).
        `format=urdf`: `multipart/form-data`, one part per file of the bundle, each part's
        *name* its path inside the bundle (`robot.urdf`, `meshes/nut.stl`); exactly one part
        ends in `.urdf`. Meshes are referenced by relative paths or `package://`,
        `model://` or `file://` URIs, always resolved inside the bundle; they may be STL,
        OBJ, PLY, COLLADA or glTF. Each link contributes the geometry `surface` picks (see
        the report's `links`); geometry urdf-rs cannot read (pybullet's `<cdf>`), a zero
        mass (stored without a mass: a search then needs `load.mass`) and an inertia that is
        not positive definite are warnings, not errors.
        Whatever the surface, faces lying inside another closed piece of the object (the
        buried faces of a convex decomposition) are dropped: the surface is the union's
        boundary (`interior_faces_dropped`). Part names that are absolute or contain `..`, `.`, empty
        components, backslashes, colons or control characters are refused (422).
        Objects are content-addressed: uploading the same object again answers 200 with the
        same id.
      parameters:
        - name: format
          in: query
          required: false
          description: |
            The file's format. A single mesh file may leave it out: the format is then
            detected from the bytes (the GLB magic, a PLY header, a binary STL's size, an
            ASCII STL's `solid`, COLLADA XML, glTF JSON, OBJ statements) and the answer's
            `detected_format` says which. A multipart bundle needs it (`urdf` or `gltf`).
            A file whose bytes are recognisably another format than the one given is a 422
            `wrong_format` naming both ("this looks like an OBJ file, not stl").
            Point clouds: `pcd` (PCL, ascii, binary or binary_compressed; fields x y z and
            optional normal_x/y/z), `xyz` (text, 3 or 6 numbers a line), `ply` with vertices
            and no faces, and `depth` (multipart: `depth` a 16-bit PNG, `intrinsics` JSON
            `{fx, fy, cx, cy}`, optional `camera_pose` JSON `{position, quaternion}` in the
            planning frame and `mask` a PNG of the same size, non-zero on the object). A cloud
            is reconstructed into a closed solid; its report's `cloud` says what was read,
            dropped and seen (docs/cloud.md).
          schema: { type: string, enum: [stl, obj, ply, dae, gltf, glb, urdf, pcd, xyz, depth] }
        - name: viewpoint
          in: query
          required: false
          description: >-
            Point clouds only: the camera's origin `x,y,z` (the upload's units, planning
            frame), toward which normals are turned and from which the unseen side is bounded;
            or `outward` for a cloud merged from several cameras (normals oriented outward
            from the solid, no carving). Default: a PCD's own VIEWPOINT, else the origin. A
            depth image's viewpoint is its camera_pose.
          schema: { type: string }
        - name: depth_scale
          in: query
          required: false
          description: 'format=depth only: metres per unit of the depth PNG.'
          schema: { type: number, exclusiveMinimum: 0, default: 0.001 }
        - name: surface
          in: query
          required: false
          description: |
            URDF only: which geometry of each link is the contact surface. `auto` takes a
            link's visual mesh when its collision geometry is a decomposition (several closed
            pieces that overlap or touch) or a convex hull coarser than the visual mesh, else
            the collision geometry; `visual` and `collision` take that geometry (the other
            when a link has none). Any other value with a mesh format is a 400.
          schema: { type: string, enum: [auto, visual, collision], default: auto }
        - name: units
          in: query
          required: false
          schema: { type: string, enum: [m, cm, mm, in], default: m }
        - name: name
          in: query
          required: false
          schema: { type: string, minLength: 1, maxLength: 200 }
        - name: crease_angle_deg
          in: query
          required: false
          description: >-
            Normals are smoothed only across edges whose two faces are less than this many
            degrees apart; sharper edges, holes' rims and non-manifold edges are creases.
            Beside a crease a contact takes its own side's normal (on a flat face, exactly
            the face normal); a contact on a crease edge itself is refused, as its normal is
            undefined. Part of the content id when not 30.
          schema: { type: number, minimum: 0, maximum: 180, default: 30 }
      requestBody:
        required: true
        description: |
          The media type goes with `format`: a mesh file's bytes as any of the raw types
          (or with no `Content-Type`), `application/json` only for a `.gltf`, and
          `multipart/form-data` for `format=urdf` (and a `.gltf` with its buffers); any
          other pairing is a 415. A body that is not a usable file of its format is a
          422, an empty one too.
        content:
          application/octet-stream:
            schema: { type: string, format: binary, minLength: 1 }
          application/sla:
            schema: { type: string, format: binary, minLength: 1 }
          application/vnd.ms-pki.stl:
            schema: { type: string, format: binary, minLength: 1 }
          application/x-ply:
            schema: { type: string, format: binary, minLength: 1 }
          model/*:
            schema: { type: string, format: binary, minLength: 1 }
          text/plain:
            schema: { type: string, minLength: 1 }
          application/json:
            schema: { type: object, description: 'A .gltf (format=gltf) with embedded buffers.' }
          multipart/form-data:
            schema:
              type: object
              description: One part per file, each named by its path in the bundle.
              minProperties: 1
              additionalProperties: { type: string, format: binary }
      responses:
        '200':
          description: This object was stored before; its id and report.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/UploadResponse' }
        '201':
          description: Stored; `Location` names the new object.
          headers:
            Location:
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/UploadResponse' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '429': { $ref: '#/components/responses/TooManyRequests' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
    get:
      operationId: objects_index
      summary: List every object, built-ins (`builtin:NAME`) first.
      responses:
        '200':
          description: The objects.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/ObjectList' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/objects/{id}:
    parameters:
      - name: id
        in: path
        required: true
        description: '`builtin:NAME` or the id an upload answered.'
        schema: { type: string }
        example: 'builtin:box'
    get:
      operationId: objects_show
      summary: Metadata and validation report of one object.
      responses:
        '200':
          description: The object.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/ObjectDetail' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
    delete:
      operationId: objects_delete
      summary: Delete an uploaded object (built-ins cannot be deleted).
      responses:
        '200':
          description: Deleted.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Deleted' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '403': { $ref: '#/components/responses/Forbidden' }
        '404': { $ref: '#/components/responses/NotFound' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/objects/{id}/mesh:
    parameters:
      - name: id
        in: path
        required: true
        description: '`builtin:NAME` or the id an upload answered.'
        schema: { type: string }
        example: 'builtin:box'
      - name: format
        in: query
        required: false
        description: '`glb` (default), binary `stl` or `obj`.'
        schema: { type: string, enum: [glb, stl, obj], default: glb }
    get:
      operationId: objects_mesh
      summary: The object's prepared surface (the triangles graspd uses, metres, object frame).
      responses:
        '200':
          description: The mesh in the format asked for.
          content:
            model/gltf-binary:
              schema: { type: string, format: binary }
            model/stl:
              schema: { type: string, format: binary }
            model/obj:
              schema: { type: string }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '429': { $ref: '#/components/responses/TooManyRequests' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/jobs:
    post:
      operationId: jobs_create
      summary: Submit a batch job of searches or evaluations.
      description: |
        Either an explicit list (`items`, each `{"search": request}` or
        `{"evaluate": request}`), or a cross-product of searches: `objects` × `hands` ×
        `loads` (objects outermost), each item `{"object", "hand", "load", "search",
        "filters", "quality"}` from the lists and the shared blocks. Items are keyed by
        the hash of their request; the job's id hashes its items, so the same job again
        answers the stored one (200). A bad item fails alone: its results line carries
        the problem the single call would answer.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/JobRequest' }
            examples:
              cross:
                summary: Two objects, one hand, two loads.
                value:
                  objects: ['builtin:can', 'builtin:box']
                  hands: ['builtin:robotiq-2f-85']
                  loads: [{ mass: 0.2 }, { mass: 0.4 }]
                  search: { candidates: 500 }
      responses:
        '202':
          description: Queued; `Location` is the job.
          headers:
            Location: { schema: { type: string } }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Job' }
        '200':
          description: The same job was submitted before; this is it.
          headers:
            Location: { schema: { type: string } }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Job' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '429': { $ref: '#/components/responses/TooManyRequests' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
    get:
      operationId: jobs_index
      summary: Every job, oldest first.
      responses:
        '200':
          description: The jobs.
          content:
            application/json:
              schema:
                type: object
                required: [jobs]
                additionalProperties: false
                properties:
                  jobs: { type: array, items: { $ref: '#/components/schemas/Job' } }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/jobs/{id}:
    parameters:
      - { name: id, in: path, required: true, schema: { type: string }, description: 'The id `POST /v1/jobs` answered.' }
    get:
      operationId: jobs_show
      summary: A job's status, counts, timings, ETA and, once done, its summary.
      responses:
        '200':
          description: The job.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Job' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
    delete:
      operationId: jobs_delete
      summary: Cancel a job; its finished items stay stored.
      responses:
        '200':
          description: The job, `cancelled` (or as it was, when it had ended).
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Job' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/jobs/{id}/results:
    parameters:
      - { name: id, in: path, required: true, schema: { type: string }, description: 'The id `POST /v1/jobs` answered.' }
    get:
      operationId: jobs_results
      summary: The results as NDJSON, one line per finished item, in item order.
      description: |
        Streamed as the items finish, until the job ends. Each line is a `JobResultLine`:
        `{index, request, request_hash, status, response | problem}`, where `response` is
        byte for byte what the single call answers (its `stats.elapsed_ms` aside) and
        `problem` the problem document it would answer.
      responses:
        '200':
          description: NDJSON lines (`JobResultLine`).
          content:
            application/x-ndjson:
              schema: { type: string }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/jobs/{id}/events:
    parameters:
      - { name: id, in: path, required: true, schema: { type: string }, description: 'The id `POST /v1/jobs` answered.' }
    get:
      operationId: jobs_events
      summary: Server-Sent Events of a job's progress.
      description: |
        `event: progress` with the `Job` as `data` whenever its status or `done` count
        changes, then one `event: end` with the final `Job`; comments keep the
        connection alive.
      responses:
        '200':
          description: An SSE stream.
          content:
            text/event-stream:
              schema:
                description: One event; its `data` is the `Job`, as JSON.
                type: object
                required: [event, data]
                properties:
                  event: { type: string, enum: [progress, end] }
                  data: { type: string }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/scenes:
    post:
      operationId: scenes_create
      summary: Store a scene (JSON or YAML).
      description: |
        The body is a `Scene`, as JSON (`application/json`) or YAML (`application/yaml`,
        `application/x-yaml`, `text/yaml`); any other or no `Content-Type` is 415. It is
        validated as a request's inline `scene` is, before it is stored: every object a
        `mesh` or `objects` entry names must exist (else 404 at its pointer), every value
        must make sense (else 422 at its pointer), and its clouds together hold at most
        `--max-scene-points` points (else 413). Scenes are content-addressed (the SHA-256
        of the scene's canonical JSON): posting the same scene again answers 200 with the
        same id. They are kept in the same store as objects and hands (a directory, or S3
        with `--store`), so every replica sees them. A request names one as
        `"scene": "scene:<id>"`.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/Scene' }
          application/yaml:
            schema: { $ref: '#/components/schemas/Scene' }
          application/x-yaml:
            schema: { $ref: '#/components/schemas/Scene' }
          text/yaml:
            schema: { $ref: '#/components/schemas/Scene' }
      responses:
        '200':
          description: This scene was stored before; its id.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SceneSummary' }
        '201':
          description: Stored; `Location` names the new scene.
          headers:
            Location:
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SceneSummary' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '429': { $ref: '#/components/responses/TooManyRequests' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
    get:
      operationId: scenes_index
      summary: List the stored scenes, sorted by id.
      responses:
        '200':
          description: The scenes.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SceneList' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/scenes/{id}:
    parameters:
      - name: id
        in: path
        required: true
        description: The id `POST /v1/scenes` answered.
        schema: { type: string }
    get:
      operationId: scenes_show
      summary: One stored scene as it was posted (canonical), as JSON or (with `Accept` preferring it) YAML.
      responses:
        '200':
          description: The scene.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Scene' }
            application/yaml:
              schema: { $ref: '#/components/schemas/Scene' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
    delete:
      operationId: scenes_delete
      summary: Delete a stored scene.
      responses:
        '200':
          description: Deleted.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Deleted' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/hands:
    post:
      operationId: hands_create
      summary: Store a hand description (JSON or YAML).
      description: |
        The body is a `HandDescription`, as JSON (`application/json`) or YAML
        (`application/yaml`, `application/x-yaml`, `text/yaml`); any other or no
        `Content-Type` is 415. It is validated like every hand description: a malformed
        one is 400, one whose values make no sense is 422, and the problem's `pointer`
        names the field (the same pointer for JSON and YAML). With a `urdf` block the
        TCP offset and the missing fingertip workspaces are derived from the URDF and
        stored with the description. Hands are content-addressed (the SHA-256 of the
        validated description's canonical JSON): posting the same description again
        answers 200 with the same id. Stored hands survive restarts. The body may be as
        large as an object upload.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/HandDescription' }
          application/yaml:
            schema: { $ref: '#/components/schemas/HandDescription' }
          application/x-yaml:
            schema: { $ref: '#/components/schemas/HandDescription' }
          text/yaml:
            schema: { $ref: '#/components/schemas/HandDescription' }
      responses:
        '200':
          description: This description was stored before; its id.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/HandCreated' }
        '201':
          description: Stored; `Location` names the new hand.
          headers:
            Location:
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/HandCreated' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '429': { $ref: '#/components/responses/TooManyRequests' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
        '507': { $ref: '#/components/responses/InsufficientStorage' }
    get:
      operationId: hands_index
      summary: List every hand, built-ins (`builtin:NAME`) and stored ones, sorted by id.
      responses:
        '200':
          description: The hands.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/HandList' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/hands/{id}:
    parameters:
      - name: id
        in: path
        required: true
        description: '`builtin:NAME` or the id `POST /v1/hands` answered.'
        schema: { type: string }
        example: 'builtin:robotiq-2f-85'
    get:
      operationId: hands_show
      summary: The full description of one hand, as JSON or (with `Accept` preferring it) YAML.
      responses:
        '200':
          description: The description.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/HandDescription' }
            application/yaml:
              schema: { $ref: '#/components/schemas/HandDescription' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
    delete:
      operationId: hands_delete
      summary: Delete a stored hand (built-ins cannot be deleted).
      responses:
        '200':
          description: Deleted.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Deleted' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '403': { $ref: '#/components/responses/Forbidden' }
        '404': { $ref: '#/components/responses/NotFound' }
        '500': { $ref: '#/components/responses/Internal' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /healthz:
    get:
      operationId: health_show
      summary: Liveness. Never needs the token; answers while searches run.
      security: []
      responses:
        '200':
          description: The process is alive.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Health' }
  /readyz:
    get:
      operationId: ready_show
      summary: Readiness. 503 while starting, once shutdown has begun, and while the shared store or queue does not answer.
      description: |
        Ready means this replica can serve: it has started, is not shutting down, and the
        object store (`--store`) and the job queue (`--queue`), when configured, answered
        their last check (each is checked every second, off the request path, so this
        answer never waits on them). The 503's `detail` says which is not.
      security: []
      responses:
        '200':
          description: Ready to serve.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Health' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /metrics:
    get:
      operationId: metrics_show
      summary: Prometheus metrics (text exposition format 0.0.4).
      description: |
        `graspd_http_requests_total{route,method,status}`,
        `graspd_http_request_duration_seconds{route,method}` (histogram),
        `graspd_candidates_evaluated_total`, `graspd_objects_stored`,
        `graspd_object_store_bytes`, `graspd_hands_stored`, `graspd_cpu_jobs_running`, `graspd_cpu_jobs_waiting`,
        `graspd_cpu_rejected_busy_total`, `graspd_cpu_rejected_overloaded_total`,
        `graspd_request_timeouts_total`, `graspd_cpu_jobs_cancelled_total`,
        `graspd_requests_too_costly_total`, `graspd_uptime_seconds`.
      responses:
        '200':
          description: The metrics.
          content:
            text/plain:
              schema: { type: string }
        '401': { $ref: '#/components/responses/Unauthorized' }
  /openapi.yaml:
    get:
      operationId: openapi_show
      summary: This document.
      responses:
        '200':
          description: The OpenAPI document.
          content:
            application/yaml:
              schema:
                type: object
                required: [openapi, info, paths, components]
        '401': { $ref: '#/components/responses/Unauthorized' }
  /viewer:
    get:
      operationId: viewer_index
      summary: The grasp viewer, a page that runs searches and draws their scenes (WebGL).
      description: |
        Static, and public like the probes: the page asks for the token when an API call
        answers 401 and sends it with every call. No third-party code, no network but
        this service.
      security: []
      responses:
        '200':
          description: The page.
          content:
            text/html:
              schema: { type: string }
  /viewer/viewer.js:
    get:
      operationId: viewer_js
      summary: The viewer's script (GLB parser, WebGL renderer, the page's logic).
      security: []
      responses:
        '200':
          description: The script.
          content:
            text/javascript:
              schema: { type: string }
  /viewer/style.css:
    get:
      operationId: viewer_css
      summary: The viewer's style sheet.
      security: []
      responses:
        '200':
          description: The style sheet.
          content:
            text/css:
              schema: { type: string }
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
  responses:
    BadRequest:
      description: Malformed JSON, a wrong type, a missing field, or a bad query parameter.
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Unauthorized:
      description: A token is configured and the request has none or a wrong one.
      headers:
        WWW-Authenticate:
          schema: { type: string, const: Bearer }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Forbidden:
      description: The object or hand is a built-in and cannot be deleted (`read-only`).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    NotFound:
      description: Unknown object or hand id (or no such route).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    MethodNotAllowed:
      description: The path exists, not with this method.
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    TooLarge:
      description: The body is over the size limit, or the request asks for more than a limit allows (candidates, triangles).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    UnsupportedMediaType:
      description: The body's Content-Type is not one the route accepts.
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Unprocessable:
      description: |
        Well-formed JSON (or a well-formed upload) whose values make no sense, e.g. mu <= 0,
        one contact, a path-traversal part name, a mesh with no usable triangle; or (type
        `urn:graspd:problem:too-costly`) an evaluate, search or pose check whose estimated
        cost is over the server's `--max-request-cost`: `pointer` names the field that
        lowers it most and `detail` the product that dominates it (docs/limits.md).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    TooManyRequests:
      description: Every CPU slot is busy and the wait queue is full.
      headers:
        Retry-After:
          schema: { type: integer }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Unavailable:
      description: |
        No CPU slot freed within the queue wait, the request ran past the request timeout,
        the service is not ready, or (type `urn:graspd:problem:unavailable`) the shared
        object store (`--store`) or job queue (`--queue`) did not answer: nothing was
        changed, and the call may be retried after `Retry-After` seconds.
      headers:
        Retry-After:
          schema: { type: integer }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    InsufficientStorage:
      description: |
        The disk under the server's data directory is full: nothing was stored (no
        half-written record is left), and every record stored before is unchanged and
        readable. Retry once space is freed.
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Internal:
      description: A bug or an I/O failure on the service's side, logged with the request's x-request-id.
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
  schemas:
    Vec3:
      type: array
      items: { type: number }
      minItems: 3
      maxItems: 3
    NullableVec3:
      oneOf:
        - { $ref: '#/components/schemas/Vec3' }
        - { type: 'null' }
    NullableNumber:
      type: [number, 'null']
    Problem:
      type: object
      description: RFC 9457 problem details, plus the JSON pointer of the offending field.
      required: [type, title, status, detail, pointer]
      properties:
        type:
          type: string
          description: '`urn:graspd:problem:<slug>`, one per kind of error.'
          pattern: '^urn:graspd:problem:[a-z-]+$'
        title: { type: string }
        status: { type: integer, minimum: 400, maximum: 599 }
        detail: { type: string, minLength: 1 }
        pointer:
          type: string
          description: RFC 6901 pointer of the offending field; "" for the whole request.
        parameter:
          type: string
          description: The query parameter at fault, for query errors.
        code:
          type: string
          description: For object load errors, the stable failure code (truncated, path_escape, too_many_triangles...).
        file:
          type: string
          description: For object load errors, the file inside the upload or bundle.
        location:
          type: string
          description: For object load errors, where in the file (a line, a triangle, a link).
        hint:
          type: string
          description: How to fix it.
    Health:
      type: object
      required: [status, version]
      properties:
        status: { type: string, enum: [ok, ready] }
        version: { type: string }
    Contact:
      type: object
      required: [position, mu]
      additionalProperties: false
      properties:
        position: { $ref: '#/components/schemas/Vec3' }
        normal:
          description: True outward surface normal, when the geometry is known (normalised; not the zero vector). `null` is the same as leaving it out.
          oneOf:
            - { $ref: '#/components/schemas/NonZeroVec3' }
            - { type: 'null' }
        mu: { type: number, exclusiveMinimum: 0, description: Real friction coefficient. }
        model:
          description: 'Default point; a `gamma` alone means soft (`null`: left out).'
          oneOf:
            - { $ref: '#/components/schemas/ContactModel' }
            - { type: 'null' }
        gamma: { type: [number, 'null'], minimum: 0, description: 'A soft contact''s torsional friction length, m (2/3 mu a for a pad pressed over a disc of radius a). Only with model soft (or no model): with model point it is a 422, and model soft without it is a 422.' }
    NonZeroVec3:
      description: A direction, any length but zero.
      allOf:
        - { $ref: '#/components/schemas/Vec3' }
        - contains: { anyOf: [{ exclusiveMinimum: 0 }, { exclusiveMaximum: 0 }] }
    ContactModel:
      type: string
      enum: [point, soft]
      description: 'point - a hard finger, |F_t| <= mu F_n; soft - a pad that also resists a twist tau about its normal, (|F_t|/mu)^2 + (|tau|/gamma)^2 <= F_n^2 (docs/contact-models.md).'
    Load:
      type: object
      required: [force]
      additionalProperties: false
      description: The wrench the fingers together must supply, a force at a point plus a free couple.
      properties:
        force: { $ref: '#/components/schemas/Vec3' }
        point: { $ref: '#/components/schemas/Vec3' }
        couple: { $ref: '#/components/schemas/Vec3' }
    EvaluateRequest:
      type: object
      required: [contacts, load]
      additionalProperties: false
      description: Unknown fields are refused (400, with the pointer of the field). An optional field given as `null` is the same as leaving it out.
      properties:
        contacts:
          type: array
          minItems: 2
          maxItems: 16
          description: More than 16 contacts is a 413.
          items: { $ref: '#/components/schemas/Contact' }
        load: { $ref: '#/components/schemas/Load' }
        method: { enum: ['I', 'II', null], default: 'I' }
        interaction: { enum: [combinatorial, paper, radial, null], default: combinatorial }
        safety: { type: [number, 'null'], exclusiveMinimum: 0, default: 1, description: The forces are built for mu / safety. }
        optimal: { type: boolean, default: false }
        object:
          type: [string, 'null']
          minLength: 1
          pattern: '^(?!builtin:$)'
          description: Project the contacts onto this object (`builtin:NAME` or a stored id) and use its true normals; an unknown one is a 404.
        quality:
          description: '`true` (the defaults), `false` or `null` (none) or the settings: also answer force closure, Ferrari-Canny epsilon, the hull volume, the GraspNet score and, with `robust`, the robust epsilon. Without an `object`, `robust.position_sigma` must be 0 (the noisy point is projected back onto a surface): else 422.'
          oneOf:
            - { type: [boolean, 'null'] }
            - { $ref: '#/components/schemas/QualitySpec' }
    QualitySpec:
      type: object
      additionalProperties: false
      description: How the quality measures are taken (docs/quality.md). `null` for a field is the same as leaving it out.
      properties:
        cone_edges: { type: [integer, 'null'], minimum: 3, maximum: 64, default: 8, description: Edges of each friction pyramid. }
        torque_scale: { type: [number, 'null'], exclusiveMinimum: 0, description: 'lambda (m), torques are divided by it; default the object''s largest centre-of-mass-to-vertex distance (GraspIt!), without an object the largest contact distance from the load point.' }
        robust:
          type: [object, 'null']
          additionalProperties: false
          description: Dex-Net's robust epsilon under Gaussian noise; seeded and deterministic.
          properties:
            samples: { type: integer, minimum: 1, maximum: 10000, default: 100 }
            position_sigma: { type: number, minimum: 0, default: 0.002, description: 'm; the noisy point is projected back onto the mesh (needs an object).' }
            normal_sigma_deg: { type: number, minimum: 0, default: 5 }
            mu_sigma: { type: number, minimum: 0, default: 0.05 }
            seed: { type: integer, minimum: 0, maximum: 18446744073709551615, default: 1 }
    QualityMeasures:
      type: object
      required: [force_closure, epsilon, volume, graspnet_score, reason, robust]
      properties:
        force_closure: { type: boolean, description: 'The contacts resist every wrench (epsilon > 0), each with its own model and mu.' }
        epsilon: { type: number, minimum: 0, description: 'Ferrari-Canny L1: radius of the largest origin-centred ball in the hull of the unit-normal-force edge wrenches; 0 when not force closure.' }
        volume: { type: number, minimum: 0, description: The 6-D volume of that hull (GraspIt!'s second measure). }
        graspnet_score: { type: [number, 'null'], description: 'GraspNet-1Billion: the smallest mu of {0.2, 0.4, 0.6, 0.8, 1.0, 1.2} at which the grasp is force closure; null at none (GraspNet writes -1).' }
        reason: { type: [string, 'null'], description: 'Why epsilon is 0: coplanar contacts, two point contacts, a single edge, the origin outside the hull...' }
        robust:
          oneOf:
            - type: object
              required: [samples, force_closure_probability, epsilon_mean, epsilon_p05]
              properties:
                samples: { type: integer, minimum: 0 }
                force_closure_probability: { type: number, minimum: 0, maximum: 1 }
                epsilon_mean: { type: number, minimum: 0 }
                epsilon_p05: { type: number, minimum: 0, description: 5th percentile of epsilon over the samples. }
                position_sigma: { type: number }
                normal_sigma_deg: { type: number }
                mu_sigma: { type: number }
                seed: { type: integer }
            - { type: 'null' }
    QualityConventions:
      type: object
      description: What another program needs to recompute epsilon and the volume.
      required: [cone_edges, torque_scale, torque_scale_source, reference, tangent_convention, soft_contacts]
      properties:
        cone_edges: { type: integer, minimum: 3 }
        torque_scale: { type: [number, 'null'], exclusiveMinimum: 0, description: 'null when the default scale overflows (contacts too far apart for a finite distance); the measures are then 0, and their reason says why.' }
        torque_scale_source: { type: string, enum: [request, object_radius, contact_radius] }
        reference: { $ref: '#/components/schemas/Vec3' }
        tangent_convention: { type: string }
        soft_contacts: { type: string }
    WrenchAxis:
      type: object
      required: [direction, point, force, moment, pitch]
      properties:
        direction: { $ref: '#/components/schemas/Vec3' }
        point: { $ref: '#/components/schemas/Vec3' }
        force: { type: number }
        moment: { type: number }
        pitch: { type: number }
    Finger:
      type: object
      required: [force, equilibrating_force, interaction_force, interaction_magnitude, lower_bound,
                 tan_phi_predicted, tan_phi_actual, normal_force, slips]
      properties:
        force: { $ref: '#/components/schemas/Vec3' }
        equilibrating_force: { $ref: '#/components/schemas/Vec3' }
        interaction_force: { $ref: '#/components/schemas/Vec3' }
        interaction_magnitude: { type: number }
        lower_bound: { type: number }
        tan_phi_predicted: { $ref: '#/components/schemas/NullableNumber' }
        tan_phi_actual: { $ref: '#/components/schemas/NullableNumber' }
        normal_force: { type: number }
        slips: { type: [boolean, 'null'] }
        mu: { type: number, description: The contact's real friction coefficient. }
        design_mu: { type: [number, 'null'], description: 'mu / safety: the friction the forces were built for; null when that overflows (a safety near 0).' }
        friction_note: { type: [string, 'null'], description: Why a tan phi is null, when one is. }
        model: { $ref: '#/components/schemas/ContactModel' }
        gamma: { type: [number, 'null'], minimum: 0, description: A soft contact's torsional friction length (m); null for a point contact. }
        torsion: { type: number, description: 'Torsional moment about the true normal (the postulated one without it), N m; 0 for a point contact.' }
        friction_use: { type: [number, 'null'], minimum: 0, description: 'Left-hand side over right of the friction limit on the true normal at the real mu (and gamma): 1 at the limit, tan_phi_actual / mu for a point contact; null without a true normal or when infinite.' }
        margin: { type: [number, 'null'], description: 'Friction to spare, mu (1 - friction_use): mu - tan_phi_actual for a point contact.' }
    Optimal:
      type: object
      required: [lp_max_interaction, socp_max_finger_force, socp_sum_normal, socp_status]
      properties:
        lp_max_interaction: { $ref: '#/components/schemas/NullableNumber' }
        socp_max_finger_force: { $ref: '#/components/schemas/NullableNumber' }
        socp_sum_normal: { $ref: '#/components/schemas/NullableNumber' }
        socp_status: { type: string, enum: [optimal, almost_optimal, infeasible, failed, skipped] }
        lp_status: { type: string, enum: [optimal, almost_optimal, infeasible, failed, skipped] }
        finger_force_ratio: { $ref: '#/components/schemas/NullableNumber' }
        interaction_ratio: { $ref: '#/components/schemas/NullableNumber' }
        normals_source: { type: string, enum: ['true', postulated, mixed] }
        socp_forces:
          oneOf:
            - { type: array, items: { $ref: '#/components/schemas/Vec3' } }
            - { type: 'null' }
        socp_torsions:
          description: The min-max SOCP's torsions about the normals (N m; 0 for point contacts).
          oneOf:
            - { type: array, items: { type: number } }
            - { type: 'null' }
    Warnings:
      description: 'Values that parse but look like a mistake of units or frames (docs/limits.md, "Plausibility"), each with the field and the likely fix; left out when there is none.'
      type: array
      items:
        type: object
        required: [pointer, detail]
        additionalProperties: false
        properties:
          pointer: { type: string, description: JSON pointer of the field in the request. }
          detail: { type: string }
    EvaluateResponse:
      type: object
      required: [status, reason, fingers, max_finger_force, max_interaction, residual]
      properties:
        warnings: { $ref: '#/components/schemas/Warnings' }
        status: { type: string, enum: [ok, infeasible, ill_posed, interaction_failed] }
        reason: { type: [string, 'null'] }
        wrench_axis:
          oneOf:
            - { $ref: '#/components/schemas/WrenchAxis' }
            - { type: 'null' }
        fingers:
          type: array
          items: { $ref: '#/components/schemas/Finger' }
        max_finger_force: { type: number }
        max_interaction: { type: number }
        residual:
          type: object
          required: [force, moment]
          properties:
            force: { type: number }
            moment: { type: number }
        optimal:
          oneOf:
            - { $ref: '#/components/schemas/Optimal' }
            - { type: 'null' }
        method: { type: string, enum: ['I', 'II'] }
        interaction: { type: string, enum: [combinatorial, paper, radial] }
        safety: { $ref: '#/components/schemas/NullableNumber' }
        interaction_rank: { type: integer, minimum: 0, description: 'k = rank E of eq (16); n - k interaction degrees of freedom.' }
        normals_source: { type: string, enum: [request, postulated, mixed, mesh] }
        object: { type: string, description: The object the contacts were projected onto (requests with `object`). }
        projections:
          type: array
          description: Where each given contact landed on the object's surface, with the true normal there (requests with `object`).
          items:
            type: object
            required: [position, normal, distance]
            properties:
              position: { $ref: '#/components/schemas/NullableVec3' }
              normal: { $ref: '#/components/schemas/NullableVec3' }
              distance: { $ref: '#/components/schemas/NullableNumber' }
        quality:
          description: With `quality` in the request.
          allOf:
            - { $ref: '#/components/schemas/QualityMeasures' }
            - type: object
              required: [conventions]
              properties:
                conventions: { $ref: '#/components/schemas/QualityConventions' }
    SearchRequest:
      type: object
      required: [object]
      additionalProperties: false
      description: Unknown fields are refused (400). An optional field given as `null` is the same as leaving it out, where its schema allows `null`.
      properties:
        object: { type: string, description: '`builtin:NAME` or a stored id; an unknown one is a 404.' }
        object_pose:
          oneOf:
            - { $ref: '#/components/schemas/ObjectPose' }
            - { type: 'null' }
        quality:
          description: '`true` (the defaults) or the settings; the measures are part of every answer, so `false` is refused (400).'
          oneOf:
            - { type: boolean, const: true }
            - { $ref: '#/components/schemas/QualitySpec' }
        filters:
          type: object
          additionalProperties: false
          description: Filters on the returned grasps; directions and boxes in the planning frame. All but min_score need hand.gripper (else 422).
          properties:
            approach_cone:
              type: [object, 'null']
              additionalProperties: false
              required: [axis, half_angle_deg]
              properties:
                axis: { $ref: '#/components/schemas/NonZeroVec3' }
                half_angle_deg: { type: number, exclusiveMinimum: 0, maximum: 180 }
            workspace:
              type: [object, 'null']
              additionalProperties: false
              description: The pose origin must lie in this axis-aligned box.
              required: [min, max]
              properties:
                min: { $ref: '#/components/schemas/Vec3' }
                max: { $ref: '#/components/schemas/Vec3' }
            min_score: { type: [number, 'null'] }
            pose_nms:
              type: [object, 'null']
              additionalProperties: false
              required: [translation, rotation_deg]
              properties:
                translation: { type: number, exclusiveMinimum: 0 }
                rotation_deg: { type: number, exclusiveMinimum: 0 }
        load: { $ref: '#/components/schemas/TaskLoad' }
        scene: { $ref: '#/components/schemas/SceneRef' }
        hand:
          description: 'A hand id (the same as `{gripper: id}`), a hand description (the same as `{gripper: description}`) or the hand settings.'
          oneOf:
            - { type: string, minLength: 1, description: '`builtin:NAME` or a stored hand''s id: the same as `{gripper: id}`.' }
            - { $ref: '#/components/schemas/HandDescription' }
            - type: object
              additionalProperties: false
              properties:
                gripper:
                  description: A hand model; `null` is none.
                  oneOf:
                    - { $ref: '#/components/schemas/HandRef' }
                    - { type: 'null' }
                fingers:
                  description: Default 3, or the hand model's finger count; a range needs min <= max (else 422).
                  oneOf:
                    - { type: integer, minimum: 2, maximum: 10 }
                    - type: object
                      required: [min, max]
                      additionalProperties: false
                      properties:
                        min: { type: integer, minimum: 2, maximum: 10 }
                        max: { type: integer, minimum: 2, maximum: 10 }
                    - { type: 'null' }
                mu: { type: [number, 'null'], exclusiveMinimum: 0 }
                safety: { type: [number, 'null'], exclusiveMinimum: 0, description: The forces are built for mu / safety (default 1.5). Not with design_mu (422). }
                design_mu: { type: [number, 'null'], exclusiveMinimum: 0, description: 'Alternative to safety: the friction the forces are built for (at most mu).' }
                max_finger_force: { type: [number, 'null'], exclusiveMinimum: 0, description: 'N; default the hand model''s max_force, or 100 N for a bare finger count.' }
                min_spacing: { type: [number, 'null'], minimum: 0, description: 'm; default the hand model''s finger_width (0 for a parallel jaw), or 0.01 for a bare finger count.' }
                max_span: { type: [number, 'null'], exclusiveMinimum: 0 }
                contact_model:
                  oneOf:
                    - { $ref: '#/components/schemas/ContactModel' }
                    - { type: 'null' }
                torsion_gamma: { type: [number, 'null'], minimum: 0, description: 'A soft pad''s torsional friction length, m; default the hand model''s (2/3) mu patch_radius for ranking, and each jaw pad''s own (2/3) mu patch.radius once the jaw has closed (docs/contact-models.md).' }
                keep_out: { $ref: '#/components/schemas/KeepOut' }
                min_pad_overlap: { type: [number, 'null'], minimum: 0, maximum: 1, description: 'The least share of each jaw pad (or rounded fingertip''s footprint) over the object where the hand closes (default 0.5); below it the grasp is refused as edge_contact.' }
        search:
          type: object
          additionalProperties: false
          properties:
            candidates: { type: integer, minimum: 1, maximum: 200000, default: 10000, description: 'At most the service''s --max-candidates (default 200000; over it, 413).' }
            seed: { type: integer, minimum: 0, maximum: 18446744073709551615, default: 1 }
            top_k: { type: integer, minimum: 1, maximum: 100, default: 10 }
            strategy: { type: string, enum: [mixed, uniform, antipodal, axis], default: mixed }
            objective:
              type: string
              enum: [load, closure, both]
              default: both
              description: 'load - hold the load, ranked by the paper''s scores; closure - force closure ranked by epsilon, no particular load; both - hold the load, epsilon joins the ranking.'
            weights:
              type: object
              additionalProperties: false
              description: Weights of the combined score (each >= 0, default 1; not all 0, else 422).
              properties:
                friction: { type: number, minimum: 0 }
                symmetry: { type: number, minimum: 0 }
                force: { type: number, minimum: 0 }
                alignment: { type: number, minimum: 0 }
                quality: { type: number, minimum: 0, description: Ferrari-Canny epsilon (objective both). }
                stability: { type: number, minimum: 0, description: 'Two-contact grasps under gravity: hanging below the pads'' line beats balancing above it.' }
                robustness: { type: number, minimum: 0, description: 'The share of perturbed hand poses that still hold (a parallel jaw''s finalists).' }
            diversity: { type: [number, 'null'], exclusiveMinimum: 0, description: 'Near-duplicate distance, m (default 10% of the bounding radius).' }
            refine: { type: boolean, default: true }
            optimal: { type: boolean, default: true, description: Solve the SOCP optimum for the returned grasps. }
            contacts_on: { type: string, enum: [observed, any], default: observed, description: 'Objects from a point cloud or depth image only: observed samples contacts on what the camera saw and refuses a set with a contact elsewhere (stats.rejected.inferred_surface); any allows the inferred surface too. A mesh''s whole surface is given.' }
            robustness: { type: boolean, default: true, description: 'Re-check a parallel jaw''s finalists at pose_noise.samples perturbed hand poses with the pose check''s code, and rank by the share that holds (docs/search.md, "Robustness").' }
            pose_noise:
              type: object
              additionalProperties: false
              description: The hand-pose error of the robustness re-check, drawn along the TCP's axes.
              properties:
                position: { type: number, minimum: 0, default: 0.002, description: 'Standard deviation of the TCP''s position error per axis, m.' }
                rotation_deg: { type: number, minimum: 0, default: 2, description: Standard deviation of the rotation vector about the TCP per axis, degrees. }
                samples: { type: integer, minimum: 1, maximum: 256, default: 32, description: Perturbed poses per grasp. }
    TaskLoad:
      type: object
      additionalProperties: false
      description: Gravity on the object's mass at its centre of mass plus a task wrench (object frame). A load whose net force is zero is a 422.
      properties:
        gravity: { $ref: '#/components/schemas/Vec3', description: 'm/s^2; default [0, 0, -9.81].' }
        mass: { type: [number, 'null'], exclusiveMinimum: 0, description: Overrides the object's mass, kg. }
        com:
          oneOf:
            - { $ref: '#/components/schemas/Vec3' }
            - { type: 'null' }
        force: { $ref: '#/components/schemas/Vec3' }
        point: { $ref: '#/components/schemas/Vec3' }
        couple: { $ref: '#/components/schemas/Vec3' }
    KeepOut:
      type: array
      description: Keep-out half-spaces; `normal` points out of the forbidden region.
      items:
        type: object
        additionalProperties: false
        required: [point, normal]
        properties:
          point: { $ref: '#/components/schemas/Vec3' }
          normal: { $ref: '#/components/schemas/NonZeroVec3' }
    GraspContact:
      type: object
      required: [position, normal, force, tan_phi_actual, margin]
      properties:
        position: { $ref: '#/components/schemas/Vec3' }
        normal: { $ref: '#/components/schemas/Vec3' }
        force: { $ref: '#/components/schemas/Vec3' }
        optimal_force: { $ref: '#/components/schemas/NullableVec3' }
        tan_phi_actual: { type: number }
        tan_phi_predicted: { $ref: '#/components/schemas/NullableNumber' }
        margin: { type: number, description: 'Friction to spare, mu (1 - friction_use): real mu minus the actual tan phi for a point contact.' }
        normal_force: { type: number }
        torsion: { type: number, description: Torsion about the true normal (N m); 0 for a point contact. }
        gamma: { type: number, minimum: 0, description: 'The torsion length the force core took for this contact, m (0 for a point): a closed jaw''s soft pad has (2/3) mu patch.radius unless the request gave hand.torsion_gamma.' }
        friction_use: { type: number, minimum: 0, description: 'Share of the friction limit used, 1 at the limit; tan_phi_actual / mu for a point contact.' }
        patch: { $ref: '#/components/schemas/Patch' }
        observed: { type: boolean, description: 'Objects from a point cloud or depth image only: whether the contact lies on what the camera saw (within 2 mm of a point); false on the surface the reconstruction inferred.' }
    Patch:
      type: object
      additionalProperties: false
      required: [area, radius, overlap]
      description: 'A parallel-jaw pad''s contact patch where the jaw closes, or a rounded fingertip''s where it rests (docs/contact-models.md): the part of the pad or tip within its 2 mm compliance of the surface. A pad''s contact is its centroid; a fingertip''s stays where it was placed.'
      properties:
        area: { type: number, minimum: 0, description: Area in contact, m^2. }
        radius: { type: number, minimum: 0, description: 'Radius of the largest disc about the contact inside the patch, m: a soft pad''s torsion length is (2/3) mu radius.' }
        overlap: { type: number, minimum: 0, maximum: 1, description: 'Share of the pad face (or the fingertip''s footprint) over the object; below min_pad_overlap the grasp is refused (edge_contact).' }
    Scores:
      type: object
      required: [friction_margin, axis_offset, force_ratio, normal_misalignment_deg]
      properties:
        friction_margin: { type: number, description: Real mu minus actual tan phi at the worst finger. }
        axis_offset: { type: number, description: Distance of the contact centroid from the wrench axis / grasp radius. }
        axis_distance: { type: number, description: That distance in metres. }
        force_ratio: { type: number, description: Largest finger force / load force. }
        normal_misalignment_deg: { type: number, description: Largest angle between postulated and true normals. }
        com_above_contact_line: { type: [number, 'null'], description: 'Two contacts under gravity: height of the centre of mass above the line between them, along -gravity (m; negative - it hangs below).' }
        socp_max_finger_force: { $ref: '#/components/schemas/NullableNumber' }
        socp_sum_normal: { $ref: '#/components/schemas/NullableNumber' }
        suboptimal_to_optimal: { $ref: '#/components/schemas/NullableNumber' }
        socp_status: { type: string, enum: [not_requested, optimal, almost_optimal, infeasible, failed, skipped] }
    Grasp:
      type: object
      required: [rank, score, scores, status, contacts, quality]
      properties:
        rank: { type: integer, minimum: 1 }
        score: { type: number }
        robustness: { type: [number, 'null'], minimum: 0, maximum: 1, description: 'The share of search.pose_noise.samples perturbed hand poses the pose check finds holding, a term of score; null without a parallel jaw or with search.robustness false.' }
        scores: { $ref: '#/components/schemas/Scores' }
        status: { type: string, enum: [ok] }
        fingers: { type: integer, minimum: 2 }
        strategy: { type: string, enum: [uniform, antipodal, axis] }
        refined: { type: boolean }
        centroid: { $ref: '#/components/schemas/Vec3' }
        contacts:
          type: array
          items: { $ref: '#/components/schemas/GraspContact' }
        max_finger_force: { type: number }
        residual:
          type: object
          required: [force, moment]
          properties:
            force: { type: number }
            moment: { type: number }
        quality: { $ref: '#/components/schemas/QualityMeasures' }
        pose: { $ref: '#/components/schemas/Pose' }
        base_pose:
          description: With a hand URDF, the pose of its base_link (pose times the inverse TCP offset).
          allOf:
            - { $ref: '#/components/schemas/Pose' }
            - type: object
              required: [link]
              properties:
                link: { type: string }
        approach: { $ref: '#/components/schemas/Vec3' }
        closing: { $ref: '#/components/schemas/Vec3' }
        width: { type: number, minimum: 0 }
        open_width: { type: number, minimum: 0 }
        pre_grasp_approach: { $ref: '#/components/schemas/Translation' }
        post_grasp_retreat: { $ref: '#/components/schemas/Translation' }
        efforts:
          type: array
          description: Force each finger pushes (N), in the hand's finger order.
          items: { type: number, minimum: 0 }
        fingertips:
          type: array
          description: Multi-finger hands only.
          items:
            type: object
            required: [finger, name, contact, position, position_in_palm, effort]
            properties:
              finger: { type: integer, minimum: 0 }
              name: { type: string }
              contact: { type: integer, minimum: 0 }
              position: { $ref: '#/components/schemas/Vec3' }
              position_in_palm: { $ref: '#/components/schemas/Vec3' }
              effort: { type: number, minimum: 0 }
              joints: { $ref: '#/components/schemas/FingerJoints' }
        moveit: { $ref: '#/components/schemas/MoveItGrasp' }
        scene: { $ref: '#/components/schemas/SceneClearance' }
    FingerJoints:
      type: object
      additionalProperties: false
      description: >-
        With a hand URDF naming fingertip_links: a finger's joint values that put its
        fingertip link's origin tip_radius out from its contact (inverse kinematics, within
        the joint limits), and those of the pre-grasp opening (the fingertip backed off
        10 mm along the normal, as far as the joints allow).
      required: [names, grasp, open]
      properties:
        names:
          type: array
          description: URDF joint names, the finger's independent joints from the palm out.
          items: { type: string }
        grasp:
          type: array
          description: Joint values at the grasp (rad, or m for a prismatic joint), in names order.
          items: { type: number }
        open:
          type: array
          description: Joint values at the pre-grasp opening, in names order.
          items: { type: number }
    HandRef:
      description: A hand model - `builtin:NAME`, a stored hand's id (POST /v1/hands), or a hand description inline.
      oneOf:
        - { type: string }
        - { $ref: '#/components/schemas/HandDescription' }
    ObjectPose:
      type: object
      additionalProperties: false
      description: The object's pose in the planning frame; every hand pose is answered in that frame.
      required: [frame_id, position, quaternion]
      properties:
        frame_id: { type: string, minLength: 1, description: 'Not blank (else 422).' }
        position: { $ref: '#/components/schemas/Vec3' }
        quaternion: { $ref: '#/components/schemas/Quaternion' }
    Quaternion:
      type: array
      description: Unit quaternion [x, y, z, w].
      items: { type: number }
      minItems: 4
      maxItems: 4
    Pose:
      type: object
      required: [frame_id, position, quaternion, matrix]
      description: A pose in the planning frame it names; the pose check takes it back as it is.
      properties:
        frame_id: { type: string, description: 'The planning frame: the request''s object_pose.frame_id, or "object".' }
        position: { $ref: '#/components/schemas/Vec3' }
        quaternion: { $ref: '#/components/schemas/Quaternion' }
        matrix:
          type: array
          description: 4x4 homogeneous matrix, row-major.
          items:
            type: array
            items: { type: number }
            minItems: 4
            maxItems: 4
          minItems: 4
          maxItems: 4
    Translation:
      type: object
      required: [direction, min_distance, desired_distance]
      properties:
        direction: { $ref: '#/components/schemas/Vec3' }
        min_distance: { type: number, minimum: 0 }
        desired_distance: { type: number, minimum: 0 }
    PoseFrame:
      type: object
      required: [frame_id, object_pose, axes, quaternion_order, units]
      properties:
        frame_id: { type: string }
        object_pose: { $ref: '#/components/schemas/Pose' }
        axes:
          type: object
          required: [approach, closing, lateral]
          properties:
            approach: { type: string, enum: ['+z'] }
            closing: { type: string, enum: ['+x'] }
            lateral: { type: string }
        quaternion_order: { type: string }
        units: { type: string }
    MoveItGrasp:
      type: object
      description: The fields of moveit_msgs/Grasp, as its ROS 2 message names them.
      required: [id, pre_grasp_posture, grasp_posture, grasp_pose, grasp_quality, pre_grasp_approach, post_grasp_retreat, post_place_retreat, max_contact_force, allowed_touch_objects]
      properties:
        id: { type: string }
        pre_grasp_posture: { $ref: '#/components/schemas/JointTrajectory' }
        grasp_posture: { $ref: '#/components/schemas/JointTrajectory' }
        grasp_pose:
          type: object
          required: [header, pose]
          properties:
            header: { $ref: '#/components/schemas/Header' }
            pose:
              type: object
              required: [position, orientation]
              properties:
                position: { $ref: '#/components/schemas/Xyz' }
                orientation:
                  type: object
                  required: [x, y, z, w]
                  properties:
                    x: { type: number }
                    y: { type: number }
                    z: { type: number }
                    w: { type: number }
        grasp_quality: { type: number }
        pre_grasp_approach: { $ref: '#/components/schemas/GripperTranslation' }
        post_grasp_retreat: { $ref: '#/components/schemas/GripperTranslation' }
        post_place_retreat: { $ref: '#/components/schemas/GripperTranslation' }
        max_contact_force: { type: number, minimum: 0 }
        allowed_touch_objects:
          type: array
          items: { type: string }
    Header:
      type: object
      required: [stamp, frame_id]
      properties:
        stamp:
          type: object
          required: [sec, nanosec]
          properties:
            sec: { type: integer }
            nanosec: { type: integer, minimum: 0 }
        frame_id: { type: string }
    Xyz:
      type: object
      required: [x, y, z]
      properties:
        x: { type: number }
        y: { type: number }
        z: { type: number }
    JointTrajectory:
      type: object
      required: [header, joint_names, points]
      properties:
        header: { $ref: '#/components/schemas/Header' }
        joint_names:
          type: array
          items: { type: string }
        points:
          type: array
          items:
            type: object
            required: [positions, velocities, accelerations, effort, time_from_start]
            properties:
              positions: { type: array, items: { type: number } }
              velocities: { type: array, items: { type: number } }
              accelerations: { type: array, items: { type: number } }
              effort: { type: array, items: { type: number } }
              time_from_start:
                type: object
                required: [sec, nanosec]
    GripperTranslation:
      type: object
      required: [direction, desired_distance, min_distance]
      properties:
        direction:
          type: object
          required: [header, vector]
          properties:
            header: { $ref: '#/components/schemas/Header' }
            vector: { $ref: '#/components/schemas/Xyz' }
        desired_distance: { type: number }
        min_distance: { type: number }
    PoseEvaluateRequest:
      type: object
      required: [object, hand, poses]
      additionalProperties: false
      description: Unknown fields are refused (400). An optional field given as `null` is the same as leaving it out, where its schema allows `null`.
      properties:
        object: { type: string }
        hand:
          description: 'A hand id, `{gripper: id}` (as /v1/search takes it) or a hand description.'
          oneOf:
            - { $ref: '#/components/schemas/HandRef' }
            - type: object
              required: [gripper]
              additionalProperties: false
              properties:
                gripper: { $ref: '#/components/schemas/HandRef' }
        poses:
          type: array
          minItems: 1
          maxItems: 1000
          description: Zero poses is a 422, more than 1000 a 413, and so is a pose check whose poses times quality.robust.samples is over 20000.
          items:
            type: object
            additionalProperties: false
            required: [position, quaternion]
            properties:
              position: { $ref: '#/components/schemas/Vec3' }
              quaternion: { $ref: '#/components/schemas/Quaternion' }
              contacts:
                type: [array, 'null']
                description: Multi-finger hands only, planning frame.
                items: { $ref: '#/components/schemas/Vec3' }
              frame_id:
                type: [string, 'null']
                description: 'The frame the pose is in (a search''s poses carry it): another than this check''s (object_pose.frame_id, or "object") is a 422 that says to send the search''s object_pose.'
              matrix:
                type: [array, 'null']
                description: The pose as a row-major 4x4 matrix (a search's poses carry it); one that disagrees with position and quaternion is a 422.
                items:
                  type: array
                  items: { type: number }
                  minItems: 4
                  maxItems: 4
                minItems: 4
                maxItems: 4
        object_pose:
          oneOf:
            - { $ref: '#/components/schemas/ObjectPose' }
            - { type: 'null' }
        load: { $ref: '#/components/schemas/TaskLoad' }
        mu: { type: [number, 'null'], exclusiveMinimum: 0 }
        safety: { type: [number, 'null'], exclusiveMinimum: 0 }
        contact_model:
          oneOf:
            - { $ref: '#/components/schemas/ContactModel' }
            - { type: 'null' }
        torsion_gamma: { type: [number, 'null'], minimum: 0 }
        clearance: { type: [number, 'null'], minimum: 0 }
        quality:
          description: '`true` (the defaults) or the settings; the measures are part of every answer, so `false` is refused (400).'
          oneOf:
            - { type: boolean, const: true }
            - { $ref: '#/components/schemas/QualitySpec' }
        keep_out: { $ref: '#/components/schemas/KeepOut' }
        scene: { $ref: '#/components/schemas/SceneRef' }
        min_pad_overlap: { type: [number, 'null'], minimum: 0, maximum: 1, description: 'As /v1/search''s hand.min_pad_overlap (default 0.5): a jaw pad or fingertip with less of itself over the object is edge_contact.' }
    PoseEvaluateResponse:
      type: object
      required: [object, hand, pose_frame, wrench, results, counts]
      properties:
        warnings: { $ref: '#/components/schemas/Warnings' }
        object: { type: string }
        hand: { type: string }
        pose_frame: { $ref: '#/components/schemas/PoseFrame' }
        quality: { $ref: '#/components/schemas/QualityConventions' }
        wrench:
          type: object
          required: [force, moment]
          properties:
            force: { $ref: '#/components/schemas/Vec3' }
            moment: { $ref: '#/components/schemas/Vec3' }
        results:
          type: array
          items:
            type: object
            required: [index, status, reason, width, contacts, efforts, max_finger_force]
            properties:
              index: { type: integer, minimum: 0 }
              status: { type: string, enum: [ok, collision, edge_contact, scene_collision, approach_blocked, retreat_blocked, aperture, force_limit, slips, unstable, infeasible, reach] }
              reason: { type: [string, 'null'] }
              width: { $ref: '#/components/schemas/NullableNumber' }
              contacts:
                type: array
                items:
                  type: object
                  required: [finger, position, normal, force, tan_phi_actual]
                  properties:
                    finger: { type: integer, minimum: 0 }
                    position: { $ref: '#/components/schemas/Vec3' }
                    normal: { $ref: '#/components/schemas/Vec3' }
                    force: { $ref: '#/components/schemas/NullableVec3' }
                    tan_phi_actual: { $ref: '#/components/schemas/NullableNumber' }
                    torsion: { $ref: '#/components/schemas/NullableNumber' }
                    friction_use: { $ref: '#/components/schemas/NullableNumber' }
                    patch: { $ref: '#/components/schemas/Patch' }
                    joints: { $ref: '#/components/schemas/FingerJoints' }
              efforts: { type: array, items: { type: number, minimum: 0 } }
              max_finger_force: { $ref: '#/components/schemas/NullableNumber' }
              com_above_contact_line: { $ref: '#/components/schemas/NullableNumber' }
              quality:
                oneOf:
                  - { $ref: '#/components/schemas/QualityMeasures' }
                  - { type: 'null' }
              scene: { $ref: '#/components/schemas/SceneClearance' }
        counts:
          type: object
          propertyNames: { enum: [aperture, approach_blocked, collision, edge_contact, force_limit, infeasible, ok, reach, retreat_blocked, scene_collision, slips, unstable] }
          additionalProperties: { type: integer, minimum: 1 }
    SearchResponse:
      type: object
      required: [object, wrench, objective, quality, grasps, stats, hint]
      properties:
        warnings: { $ref: '#/components/schemas/Warnings' }
        object:
          type: object
          required: [id]
          properties:
            id: { type: string }
            name: { type: string }
            mass: { type: number }
            com: { $ref: '#/components/schemas/Vec3' }
            bounding_box:
              type: array
              items: { $ref: '#/components/schemas/Vec3' }
              minItems: 2
              maxItems: 2
        frame: { type: string }
        units: { type: string }
        wrench:
          type: object
          required: [force, moment]
          properties:
            force: { $ref: '#/components/schemas/Vec3' }
            moment: { $ref: '#/components/schemas/Vec3' }
            axis:
              oneOf:
                - { $ref: '#/components/schemas/WrenchAxis' }
                - { type: 'null' }
        hand:
          type: object
          description: The hand as the search used it (with its `gripper` model, or null).
        pose_frame: { $ref: '#/components/schemas/PoseFrame' }
        objective: { type: string, enum: [load, closure, both] }
        quality: { $ref: '#/components/schemas/QualityConventions' }
        grasps:
          type: array
          items: { $ref: '#/components/schemas/Grasp' }
        stats:
          type: object
          required: [candidates, evaluated, rejected, elapsed_ms]
          properties:
            candidates: { type: integer, minimum: 0 }
            generated: { type: integer, minimum: 0 }
            generation_failed: { type: integer, minimum: 0 }
            evaluated: { type: integer, minimum: 0 }
            feasible: { type: integer, minimum: 0 }
            posed: { type: integer, minimum: 0, description: 'Feasible candidates a hand pose was planned for: best first, until the best list was full.' }
            rejected:
              type: object
              additionalProperties: { type: integer, minimum: 0 }
            by_strategy:
              type: object
              additionalProperties: { type: integer, minimum: 0 }
            refined: { type: integer, minimum: 0 }
            by_obstacle:
              type: array
              description: 'With a scene: each obstacle and the hand poses it refused (scene_collision, approach_blocked, retreat_blocked), counted at the first obstacle met.'
              items:
                type: object
                required: [obstacle, refused]
                properties:
                  obstacle: { type: string }
                  refused: { type: integer, minimum: 0 }
            elapsed_ms: { type: number, minimum: 0 }
        hint: { type: [string, 'null'] }
    ObjectReport:
      type: object
      description: The validation report of a loaded object, all lengths in metres.
      required: [triangle_count, vertex_count, bbox_min, bbox_max, surface_area, volume, volume_centroid,
                 watertight, boundary_edges, non_manifold_edges, orientation_conflicts, components,
                 degenerate_removed, duplicates_merged, unused_vertices_removed, flipped, units,
                 crease_angle_deg, warnings, closed_components, interior_faces_dropped, surface,
                 surface_requested, surface_reason, scene_meshes, links, merged_links]
      properties:
        detected_format: { type: string, enum: [stl, obj, ply, dae, gltf, glb], description: 'An upload sent without format (its answer only): the format its bytes were recognised as.' }
        cloud:
          type: object
          description: 'An object reconstructed from a point cloud or depth image (docs/cloud.md): what was read, dropped and seen. Its centre of mass is the reconstructed solid''s centroid, an estimate from a partial view (the report warns); load.com overrides it. It has no mass: a gravity load needs load.mass.'
          additionalProperties: false
          required: [source, points_read, dropped_nan, dropped_outliers, points_used, spacing, normals, orientation, viewpoint, symmetry_plane, cell, distance_mean, distance_p95, observed_fraction]
          properties:
            source: { type: string, enum: [pcd, ply, xyz, depth] }
            points_read: { type: integer, minimum: 0, description: 'Points in the file (a depth image: pixels with a reading on the object).' }
            dropped_nan: { type: integer, minimum: 0, description: Points with a NaN or infinite coordinate, dropped and counted. }
            dropped_outliers: { type: integer, minimum: 0, description: 'Dropped by the statistical outlier test (mean distance to the 16 nearest more than 2 sigma above the cloud''s mean).' }
            points_used: { type: integer, minimum: 0 }
            spacing: { type: number, minimum: 0, description: Median distance between neighbouring points (m). }
            normals: { type: string, enum: [file, estimated] }
            orientation: { type: string, enum: [viewpoint, outward] }
            viewpoint: { oneOf: [{ $ref: '#/components/schemas/Vec3' }, { type: 'null' }] }
            symmetry_plane:
              description: 'One camera only: the plane the seen points were mirrored in to shape the unseen back (docs/cloud.md, "The unseen back"); null when the part did not look symmetric, or for merged views. Mirrored points never make surface observed.'
              oneOf:
                - type: object
                  additionalProperties: false
                  required: [point, normal]
                  properties:
                    point: { $ref: '#/components/schemas/Vec3' }
                    normal: { $ref: '#/components/schemas/Vec3' }
                - { type: 'null' }
            cell: { type: number, exclusiveMinimum: 0, description: The reconstruction grid's cell (m). }
            distance_mean: { type: number, minimum: 0, description: Mean distance from the points to the reconstructed surface (m). }
            distance_p95: { type: number, minimum: 0, description: Its 95th percentile (m). }
            observed_fraction: { type: number, minimum: 0, maximum: 1, description: 'The share of the surface area within 2 mm of a point: what the camera saw. The rest was inferred.' }
        triangle_count: { type: integer, minimum: 0, description: Triangles after cleaning. }
        vertex_count: { type: integer, minimum: 0 }
        bbox_min: { $ref: '#/components/schemas/Vec3' }
        bbox_max: { $ref: '#/components/schemas/Vec3' }
        surface_area: { type: number, minimum: 0, description: m². }
        volume: { type: [number, 'null'], description: 'm³, when the mesh is watertight.' }
        volume_centroid: { $ref: '#/components/schemas/NullableVec3' }
        watertight: { type: boolean, description: Closed, manifold and consistently oriented. }
        boundary_edges: { type: integer, minimum: 0, description: Edges with one triangle (holes). }
        non_manifold_edges: { type: integer, minimum: 0 }
        orientation_conflicts: { type: integer, minimum: 0 }
        components: { type: integer, minimum: 0 }
        degenerate_removed: { type: integer, minimum: 0 }
        duplicates_merged: { type: integer, minimum: 0 }
        unused_vertices_removed: { type: integer, minimum: 0 }
        flipped: { type: integer, minimum: 0, description: Triangles flipped to face outward (an inside-out mesh is flipped whole). }
        units: { type: string, enum: [m, cm, mm, in], description: The units the upload was declared in. }
        crease_angle_deg: { type: number, minimum: 0, maximum: 180, description: 'The crease angle the normals were built with (degrees; the upload''s crease_angle_deg, default 30).' }
        warnings:
          type: array
          items: { type: string }
        closed_components: { type: integer, minimum: 0, description: Pieces that are closed solids. }
        interior_faces_dropped:
          type: integer
          minimum: 0
          description: Faces dropped (or cut back) because they lie inside another closed piece.
        surface:
          type: string
          enum: [mesh, visual, collision, mixed, cloud]
          description: 'The surface the object was built from: visual, collision, mixed (its links took different ones), mesh for a mesh file, or cloud for one reconstructed from points (report.cloud).'
        surface_requested:
          type: string
          enum: [mesh, auto, visual, collision, cloud]
          description: The `surface` asked for; `mesh` for a mesh file, `cloud` for a point cloud or depth image.
        surface_reason: { type: string, description: 'Why that surface: what was asked for, or under auto what each link''s geometry showed (links[i].reason).' }
        scene_meshes:
          type: array
          description: The scene's meshes (COLLADA geometries, glTF primitives), prefixed by their file inside a URDF bundle.
          items: { type: string }
        links:
          type: array
          description: What each URDF link contributed (empty for a mesh file).
          items: { $ref: '#/components/schemas/LinkReport' }
        merged_links:
          type: array
          description: The links merged into one rigid body through fixed joints (empty for one link).
          items: { type: string }
    LinkReport:
      type: object
      required: [name, geometry, reason, components, closed_components, files]
      properties:
        name: { type: string }
        geometry: { type: string, enum: [collision, visual, none] }
        reason: { type: string, description: Why that geometry was taken. }
        components: { type: integer, minimum: 0 }
        closed_components: { type: integer, minimum: 0 }
        files:
          type: array
          items: { type: string }
    JobRequest:
      description: An explicit list of requests, or a cross-product of searches.
      oneOf:
        - type: object
          required: [items]
          additionalProperties: false
          properties:
            items:
              type: array
              minItems: 1
              items:
                oneOf:
                  - type: object
                    required: [search]
                    additionalProperties: false
                    properties:
                      search:
                        type: object
                        description: A `SearchRequest`. One the single call would refuse is taken all the same and fails alone, its problem in its results line.
                  - type: object
                    required: [evaluate]
                    additionalProperties: false
                    properties:
                      evaluate:
                        type: object
                        description: An `EvaluateRequest` or `PoseEvaluateRequest`, taken as a search item is.
        - type: object
          required: [objects]
          additionalProperties: false
          properties:
            objects: { type: array, minItems: 1, items: { type: string } }
            hands:
              type: [array, 'null']
              description: Each a hand reference (the search's `hand.gripper`) or a search `hand` block; absent, `null` or empty, the searches name no hand.
              items:
                oneOf:
                  - { type: string }
                  - { type: object }
            loads:
              type: [array, 'null']
              description: Each a search `load` block; absent, `null` or empty, the searches give none.
              items: { type: object }
            search: { type: [object, 'null'], description: The `search` block every item shares. }
            filters: { type: [object, 'null'], description: The `filters` block every item shares. }
            quality: { description: The `quality` block every item shares. }
            scene: { description: 'The `scene` every item shares (a `SceneRef`). Taken as given, as an explicit item is: an item whose scene the single call would refuse fails alone, its problem in its results line.' }
    Job:
      type: object
      required: [id, status, total, done, failed, created, started, finished, elapsed_s, items_per_s, eta_s]
      additionalProperties: false
      properties:
        id: { type: string }
        status: { type: string, enum: [queued, running, done, failed, cancelled] }
        total: { type: integer, minimum: 1 }
        done: { type: integer, minimum: 0, description: Finished items, failed ones included. }
        failed: { type: integer, minimum: 0, description: Finished items whose call failed. }
        created: { type: number, description: Seconds since the Unix epoch. }
        started: { type: [number, 'null'] }
        finished: { type: [number, 'null'] }
        elapsed_s: { type: [number, 'null'] }
        items_per_s: { type: [number, 'null'] }
        eta_s: { type: [number, 'null'] }
        error: { type: string }
        summary:
          type: object
          required: [rows]
          additionalProperties: false
          properties:
            rows:
              type: array
              items:
                type: object
                required: [object, hand, items, found, best_score, median_epsilon, failures]
                additionalProperties: false
                properties:
                  object: { type: string }
                  hand: { type: string }
                  items: { type: integer, minimum: 0 }
                  found: { type: integer, minimum: 0 }
                  best_score: { type: [number, 'null'] }
                  median_epsilon: { type: [number, 'null'] }
                  failures: { type: object, additionalProperties: { type: integer, minimum: 0 } }
    JobResultLine:
      description: One line of `GET /v1/jobs/{id}/results` and of `graspd batch --out`.
      type: object
      required: [index, request, request_hash, status]
      additionalProperties: false
      properties:
        index: { type: integer, minimum: 0 }
        request: { type: object }
        request_hash: { type: string }
        status: { type: string, enum: [ok, failed] }
        response: { type: object, description: The single call's answer. }
        replica:
          type: string
          description: |
            The replica that computed this result (`--replica`; by default the host name
            and process id). Absent in `graspd batch` output.
        problem: { $ref: '#/components/schemas/Problem' }
    ObjectSummary:
      type: object
      required: [id, name, builtin, format, triangles, mass, com]
      properties:
        id: { type: string }
        name: { type: string }
        builtin: { type: boolean }
        format: { type: string, enum: [builtin, stl, obj, ply, dae, gltf, glb, urdf, pcd, xyz, depth] }
        triangles: { type: [integer, 'null'], minimum: 0 }
        mass: { $ref: '#/components/schemas/NullableNumber' }
        com: { $ref: '#/components/schemas/NullableVec3' }
    ObjectList:
      type: object
      required: [objects]
      properties:
        objects:
          type: array
          items: { $ref: '#/components/schemas/ObjectSummary' }
    ObjectDetail:
      allOf:
        - { $ref: '#/components/schemas/ObjectSummary' }
        - type: object
          required: [report]
          properties:
            report: { $ref: '#/components/schemas/ObjectReport' }
    UploadResponse:
      description: The same document as GET /v1/objects/{id}; its report has detected_format when the upload gave no format.
      allOf:
        - { $ref: '#/components/schemas/ObjectDetail' }
    Deleted:
      type: object
      required: [id, deleted]
      properties:
        id: { type: string }
        deleted: { type: boolean, const: true }
    HandKind:
      type: string
      enum: [parallel_jaw, multi_finger]
    HandWorkspace:
      description: A fingertip's reachable region in the palm frame. An empty one (r_max <= r_min, z_max <= z_min, max <= min) is a 422.
      oneOf:
        - type: object
          additionalProperties: false
          required: [shape, r_min, r_max, z_min, z_max]
          properties:
            shape: { const: annulus }
            r_min: { type: number, minimum: 0 }
            r_max: { type: number, exclusiveMinimum: 0 }
            z_min: { type: number }
            z_max: { type: number }
            azimuth_deg:
              type: [array, 'null']
              description: '[lo, hi] degrees, lo < hi <= lo + 360 (else 422).'
              items: { type: number }
              minItems: 2
              maxItems: 2
        - type: object
          additionalProperties: false
          required: [shape, min, max]
          properties:
            shape: { const: box }
            min: { $ref: '#/components/schemas/Vec3' }
            max: { $ref: '#/components/schemas/Vec3' }
    HandFinger:
      type: object
      additionalProperties: false
      required: [name, pad_normal]
      properties:
        name: { type: string, minLength: 1, description: Not blank (else 422). }
        workspace:
          $ref: '#/components/schemas/HandWorkspace'
          description: Required unless the hand has a `urdf` block naming this finger's fingertip link, from which it is derived (and then always present in answers).
        pad_normal:
          description: '`"radial"` (towards the palm axis) or a fixed direction in the palm frame (of length at least 1e-6, else 422).'
          oneOf:
            - { const: radial }
            - { $ref: '#/components/schemas/NonZeroVec3' }
    HandUrdf:
      type: object
      additionalProperties: false
      description: |
        A URDF of the hand from which the TCP offset and the fingertip workspaces are
        read. `tcp_link`'s frame is the TCP (palm) frame and must follow the convention
        (+Z approach, +X closing). A fingertip's workspace, when not given, is the box of
        its link origin over a grid of the joint values (within the joint limits)
        between the palm and that fingertip, padded by 5 mm. A URDF that does not parse,
        or links it does not have, are a 422.
      required: [xml, base_link, tcp_link]
      properties:
        xml: { type: string, description: The URDF document. }
        base_link: { type: string, description: The link the hand is mounted by (the flange). }
        tcp_link: { type: string, description: The link whose frame is the TCP (palm) frame. }
        fingertip_links:
          type: array
          description: One link per finger, in the order of `fingertips.fingers`; required for a multi_finger hand.
          items: { type: string }
        tcp_in_base:
          description: Derived (always present in answers) - the TCP frame in `base_link`'s frame at zero joint values. When given, it must match the URDF (else 422); `null` is the same as leaving it out.
          oneOf:
            - { $ref: '#/components/schemas/HandPose' }
            - { type: 'null' }
    HandPose:
      type: object
      additionalProperties: false
      required: [position, quaternion_xyzw]
      properties:
        position: { $ref: '#/components/schemas/Vec3' }
        quaternion_xyzw:
          type: array
          items: { type: number }
          minItems: 4
          maxItems: 4
    HandDescription:
      type: object
      additionalProperties: false
      description: |
        A gripper as the planner models it, in SI units (angles in degrees). TCP frame:
        +Z approach, +X closing, origin between the pads at mid-pad; for a multi_finger
        hand the same axes describe the palm frame. Values that contradict each other
        are a 422: min_aperture > max_aperture, pad_length > finger_depth, fingertips
        on a parallel jaw or none on a multi_finger hand, a fingertips.count that is
        not the number of fingers, a soft pad without its patch_radius. An optional
        field given as `null` is the same as leaving it out, where its schema allows
        `null`.
      required: [name, type, min_aperture, max_aperture, finger_width, finger_depth, finger_thickness,
                 pad_length, palm, max_force, mu]
      if:
        not:
          required: [urdf]
          properties: { urdf: { type: object } }
      then:
        description: Without a urdf block every finger gives its workspace (a missing one is a 400).
        properties:
          fingertips:
            properties:
              fingers:
                items: { required: [workspace] }
      properties:
        name: { type: string, minLength: 1, description: Not blank (else 422). }
        type: { $ref: '#/components/schemas/HandKind' }
        frame:
          type: object
          additionalProperties: false
          required: [approach, closing]
          properties:
            approach: { const: '+z' }
            closing: { const: '+x' }
        min_aperture: { type: number, minimum: 0 }
        max_aperture: { type: number, exclusiveMinimum: 0 }
        finger_width: { type: number, exclusiveMinimum: 0 }
        finger_depth: { type: number, exclusiveMinimum: 0 }
        finger_thickness: { type: number, exclusiveMinimum: 0 }
        pad_length: { type: number, exclusiveMinimum: 0, description: '<= finger_depth.' }
        palm:
          type: object
          additionalProperties: false
          required: [x, y, z]
          properties:
            x: { type: number, exclusiveMinimum: 0 }
            y: { type: number, exclusiveMinimum: 0 }
            z: { type: number, exclusiveMinimum: 0 }
        max_force: { type: number, exclusiveMinimum: 0 }
        mu: { type: number, exclusiveMinimum: 0 }
        contact:
          type: object
          additionalProperties: false
          description: 'How a pad touches: point (default) or soft with its contact patch; a soft pad''s torsional friction length is gamma = (2/3) mu patch_radius.'
          properties:
            model: { $ref: '#/components/schemas/ContactModel' }
            patch_radius: { type: [number, 'null'], exclusiveMinimum: 0, description: 'Radius of the disc a pad presses on an object (m); required for soft.' }
        fingertips:
          type: [object, 'null']
          additionalProperties: false
          description: Required for a multi_finger hand, absent (or null) for a parallel jaw.
          required: [count, fingers]
          properties:
            count: { type: integer, minimum: 1, maximum: 10 }
            pad_cone_deg: { type: number, exclusiveMinimum: 0, maximum: 180, default: 90 }
            tip_radius: { type: number, exclusiveMinimum: 0, maximum: 0.1, description: 'Radius of the rounded fingertips, m. Given, each contact carries the patch a sphere of this radius pressed in by the 2 mm compliance touches, and a tip with less than min_pad_overlap of its footprint over the object is refused as edge_contact (docs/contact-models.md, Fingertips). Absent: point fingertips, no patch.' }
            fingers:
              type: array
              description: Exactly `count` fingers.
              items: { $ref: '#/components/schemas/HandFinger' }
        urdf:
          oneOf:
            - { $ref: '#/components/schemas/HandUrdf' }
            - { type: 'null' }
    SceneRef:
      description: 'The obstacles around the object, in the planning frame (the object stands where `object_pose` says): a `Scene` inline, or a stored one as `"scene:<id>"` (an unknown id is a 404; another string a 422). Needs a hand model (else 422). An empty scene is the same as none.'
      oneOf:
        - { type: string }
        - { $ref: '#/components/schemas/Scene' }
        - { type: 'null' }
    Scene:
      type: object
      additionalProperties: false
      description: 'Obstacles in the planning frame (docs/scenes.md). A hand pose is refused when the hand at its pre-grasp opening, its straight approach or its retreat with the object held comes within `clearance` of any of them. The object overlapping an obstacle by more than `clearance` is a 422 that names the obstacle and the depth.'
      properties:
        obstacles:
          type: array
          items: { $ref: '#/components/schemas/Obstacle' }
        objects:
          type: array
          description: Clutter - other stored objects (or built-ins), each an obstacle. The grasped object may be listed too and is then skipped (the entry of the same object within a quarter of its bounding radius of object_pose).
          items: { $ref: '#/components/schemas/SceneObject' }
        clearance: { type: [number, 'null'], minimum: 0, default: 0.005, description: 'm: the distance the hand keeps from every obstacle.' }
    ScenePose:
      type: object
      additionalProperties: false
      description: A pose in the planning frame; each field defaults to the identity's.
      properties:
        position: { $ref: '#/components/schemas/Vec3' }
        quaternion: { $ref: '#/components/schemas/Quaternion' }
    SceneObject:
      type: object
      additionalProperties: false
      required: [object]
      properties:
        object: { type: string, description: '`builtin:NAME` or a stored id (unknown, 404).' }
        name: { type: [string, 'null'] }
        pose:
          oneOf:
            - { $ref: '#/components/schemas/ScenePose' }
            - { type: 'null' }
    Obstacle:
      type: object
      additionalProperties: false
      description: 'An optional name (answers and hints call it so; else `obstacles/i`), a pose (the identity when left out) and exactly one shape (none or two is a 422).'
      properties:
        name: { type: [string, 'null'] }
        pose:
          oneOf:
            - { $ref: '#/components/schemas/ScenePose' }
            - { type: 'null' }
        box:
          type: [object, 'null']
          additionalProperties: false
          required: [size]
          description: Centred on the pose.
          properties:
            size:
              type: array
              description: Edge lengths along the pose's X, Y, Z (m), each > 0.
              items: { type: number, exclusiveMinimum: 0 }
              minItems: 3
              maxItems: 3
        cylinder:
          type: [object, 'null']
          additionalProperties: false
          required: [radius, height]
          description: Along +Z of the pose, centred on it.
          properties:
            radius: { type: number, exclusiveMinimum: 0 }
            height: { type: number, exclusiveMinimum: 0 }
        sphere:
          type: [object, 'null']
          additionalProperties: false
          required: [radius]
          properties:
            radius: { type: number, exclusiveMinimum: 0 }
        plane:
          type: [object, 'null']
          additionalProperties: false
          required: [normal]
          description: A half-space, solid on the side opposite `normal` (a table top, a wall), in the pose's frame.
          properties:
            normal: { $ref: '#/components/schemas/NonZeroVec3' }
            point: { $ref: '#/components/schemas/Vec3' }
        mesh:
          type: [object, 'null']
          additionalProperties: false
          required: [object]
          properties:
            object: { type: string, description: '`builtin:NAME` or a stored id (unknown, 404).' }
        points:
          type: [object, 'null']
          additionalProperties: false
          description: 'A sensed cloud in the pose''s frame, voxelised (one point a cell, at the cell''s centre): exactly one of `points` and `points_f32` (else 422). All clouds of a scene together hold at most --max-scene-points (default 1000000, else 413).'
          properties:
            points:
              type: [array, 'null']
              items: { $ref: '#/components/schemas/Vec3' }
            points_f32: { type: [string, 'null'], description: Base64 of little-endian f32 triples. }
            voxel: { type: [number, 'null'], exclusiveMinimum: 0, default: 0.005, description: m. }
    SceneClearance:
      type: object
      required: [min_distance, nearest]
      description: How far the hand at its pre-grasp opening stays from the scene.
      properties:
        min_distance: { type: number, description: m. }
        nearest: { type: string, description: 'The nearest obstacle''s name, else its place (`obstacles/2`, `objects/0`).' }
    SceneSummary:
      type: object
      required: [id, obstacles, clearance, points]
      properties:
        id: { type: string, description: 'A request names it as "scene:<id>".' }
        obstacles: { type: array, items: { type: string }, description: 'Each obstacle''s label: `obstacles` first, then `objects`.' }
        clearance: { type: number, minimum: 0 }
        points: { type: integer, minimum: 0, description: Cloud points as given (before voxelising). }
    SceneList:
      type: object
      required: [scenes]
      properties:
        scenes:
          type: array
          items: { $ref: '#/components/schemas/SceneSummary' }
    HandSummary:
      type: object
      required: [id, name, type, fingers, max_aperture, max_force]
      properties:
        id: { type: string, description: '`builtin:NAME` or the content id of a stored hand.' }
        name: { type: string }
        type: { $ref: '#/components/schemas/HandKind' }
        fingers: { type: integer, minimum: 1 }
        max_aperture: { type: number }
        max_force: { type: number }
    HandList:
      type: object
      required: [hands]
      properties:
        hands:
          type: array
          items: { $ref: '#/components/schemas/HandSummary' }
    HandCreated:
      type: object
      required: [id, name, type, fingers, description]
      properties:
        warnings: { $ref: '#/components/schemas/Warnings' }
        id: { type: string }
        name: { type: string }
        type: { $ref: '#/components/schemas/HandKind' }
        fingers: { type: integer, minimum: 1 }
        description: { $ref: '#/components/schemas/HandDescription' }
