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
    `/healthz` and `/readyz` needs `Authorization: Bearer <token>`.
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
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/EvaluateRequest' }
      responses:
        '200':
          description: The force distribution (its `status` says whether it is usable).
          content:
            application/json:
              schema: { $ref: '#/components/schemas/EvaluateResponse' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '429': { $ref: '#/components/responses/TooManyRequests' }
        '500': { $ref: '#/components/responses/Internal' }
        '501': { $ref: '#/components/responses/NotImplemented' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/search:
    post:
      operationId: search
      summary: Find ranked grasps (contact sets and forces) on an object under a load.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/SearchRequest' }
      responses:
        '200':
          description: Ranked grasps with their scores, and statistics of the search.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/SearchResponse' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '401': { $ref: '#/components/responses/Unauthorized' }
        '404': { $ref: '#/components/responses/NotFound' }
        '413': { $ref: '#/components/responses/TooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/Unprocessable' }
        '429': { $ref: '#/components/responses/TooManyRequests' }
        '500': { $ref: '#/components/responses/Internal' }
        '501': { $ref: '#/components/responses/NotImplemented' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /v1/objects:
    post:
      operationId: objects_create
      summary: Upload a mesh (raw body) or a URDF bundle (multipart).
      description: |
        `format=stl|obj|ply`: the request body is the raw mesh file
        (`Content-Type: application/octet-stream`, `model/*` or `text/plain`).
        `format=urdf`: `multipart/form-data`, one part per file of the bundle, each part's
        *name* its path inside the bundle (`robot.urdf`, `meshes/nut.stl`); exactly one part
        ends in `.urdf`. Part names that are absolute or contain `..`, `.`, empty
        components, backslashes, colons or control characters are refused (422).
        Objects are content-addressed: uploading the same object again answers 200 with the
        same id.
      parameters:
        - name: format
          in: query
          required: true
          schema: { type: string, enum: [stl, obj, ply, urdf] }
        - name: units
          in: query
          required: false
          schema: { type: string, enum: [m, cm, mm, in], default: m }
        - name: name
          in: query
          required: false
          schema: { type: string, minLength: 1, maxLength: 200 }
      requestBody:
        required: true
        content:
          application/octet-stream:
            schema: { type: string, contentMediaType: application/octet-stream }
          multipart/form-data:
            schema:
              type: object
              additionalProperties: { type: string, contentMediaType: application/octet-stream }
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
        '501': { $ref: '#/components/responses/NotImplemented' }
        '503': { $ref: '#/components/responses/Unavailable' }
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
      summary: Readiness. 503 while starting and once shutdown has begun.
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
        `graspd_object_store_bytes`, `graspd_cpu_jobs_running`, `graspd_cpu_jobs_waiting`,
        `graspd_cpu_rejected_busy_total`, `graspd_cpu_rejected_overloaded_total`,
        `graspd_request_timeouts_total`, `graspd_uptime_seconds`.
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
              schema: { type: string }
        '401': { $ref: '#/components/responses/Unauthorized' }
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
      description: The object is a built-in and cannot be deleted.
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    NotFound:
      description: Unknown object id (or no such route).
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
      description: Well-formed JSON (or a well-formed upload) whose values make no sense, e.g. mu <= 0, one contact, a path-traversal part name, a mesh with no usable triangle.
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
      description: No CPU slot freed within the queue wait, the request ran past the request timeout, or the service is not ready.
      headers:
        Retry-After:
          schema: { type: integer }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    NotImplemented:
      description: The operation's backend is not part of this build.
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
    Health:
      type: object
      required: [status, version]
      properties:
        status: { type: string, enum: [ok, ready] }
        version: { type: string }
    Contact:
      type: object
      required: [position, mu]
      properties:
        position: { $ref: '#/components/schemas/Vec3' }
        normal:
          $ref: '#/components/schemas/Vec3'
          description: True outward unit surface normal, when the geometry is known.
        mu: { type: number, exclusiveMinimum: 0, description: Real friction coefficient. }
    Load:
      type: object
      description: The wrench the fingers together must supply, a force at a point plus a free couple.
      properties:
        force: { $ref: '#/components/schemas/Vec3' }
        point: { $ref: '#/components/schemas/Vec3' }
        couple: { $ref: '#/components/schemas/Vec3' }
    EvaluateRequest:
      type: object
      required: [contacts, load]
      properties:
        contacts:
          type: array
          minItems: 2
          maxItems: 16
          items: { $ref: '#/components/schemas/Contact' }
        load: { $ref: '#/components/schemas/Load' }
        method: { type: string, enum: ['I', 'II'], default: 'I' }
        interaction: { type: string, enum: [combinatorial, paper, radial], default: combinatorial }
        safety: { type: number, exclusiveMinimum: 0, default: 1, description: The forces are built for mu / safety. }
        optimal: { type: boolean, default: false }
        object:
          type: string
          description: Project the contacts onto this object (`builtin:NAME` or a stored id) and use its true normals.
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
    Optimal:
      type: object
      required: [lp_max_interaction, socp_max_finger_force, socp_sum_normal, socp_status]
      properties:
        lp_max_interaction: { $ref: '#/components/schemas/NullableNumber' }
        socp_max_finger_force: { $ref: '#/components/schemas/NullableNumber' }
        socp_sum_normal: { $ref: '#/components/schemas/NullableNumber' }
        socp_status: { type: string }
    EvaluateResponse:
      type: object
      required: [status, reason, fingers, max_finger_force, max_interaction, residual]
      properties:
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
    SearchRequest:
      type: object
      required: [object]
      properties:
        object: { type: string, description: '`builtin:NAME` or a stored id.' }
        load:
          type: object
          properties:
            gravity: { $ref: '#/components/schemas/Vec3' }
            mass: { type: number, exclusiveMinimum: 0, description: Overrides the object's mass, kg. }
            force: { $ref: '#/components/schemas/Vec3' }
            point: { $ref: '#/components/schemas/Vec3' }
            couple: { $ref: '#/components/schemas/Vec3' }
        hand:
          type: object
          properties:
            fingers:
              oneOf:
                - { type: integer, minimum: 2, maximum: 10 }
                - type: object
                  required: [min, max]
                  properties:
                    min: { type: integer, minimum: 2, maximum: 10 }
                    max: { type: integer, minimum: 2, maximum: 10 }
            mu: { type: number, exclusiveMinimum: 0 }
            safety: { type: number, exclusiveMinimum: 0 }
            max_finger_force: { type: number, exclusiveMinimum: 0 }
            min_spacing: { type: number, minimum: 0 }
            max_span: { type: number, exclusiveMinimum: 0 }
            keep_out:
              type: array
              items:
                type: object
                required: [point, normal]
                properties:
                  point: { $ref: '#/components/schemas/Vec3' }
                  normal: { $ref: '#/components/schemas/Vec3' }
        search:
          type: object
          properties:
            candidates: { type: integer, minimum: 1, description: At most the service's --max-candidates. }
            seed: { type: integer, minimum: 0 }
            top_k: { type: integer, minimum: 1 }
            strategy: { type: string, enum: [mixed, uniform, antipodal, axis] }
    GraspContact:
      type: object
      required: [position, normal, force, tan_phi_actual, margin]
      properties:
        position: { $ref: '#/components/schemas/Vec3' }
        normal: { $ref: '#/components/schemas/Vec3' }
        force: { $ref: '#/components/schemas/Vec3' }
        tan_phi_actual: { $ref: '#/components/schemas/NullableNumber' }
        margin: { $ref: '#/components/schemas/NullableNumber' }
    Grasp:
      type: object
      required: [rank, score, scores, status, contacts]
      properties:
        rank: { type: integer, minimum: 1 }
        score: { type: number }
        scores:
          type: object
          additionalProperties: { $ref: '#/components/schemas/NullableNumber' }
        status: { type: string }
        contacts:
          type: array
          items: { $ref: '#/components/schemas/GraspContact' }
    SearchResponse:
      type: object
      required: [object, wrench, grasps, stats, hint]
      properties:
        object:
          type: object
          required: [id]
          properties:
            id: { type: string }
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
        grasps:
          type: array
          items: { $ref: '#/components/schemas/Grasp' }
        stats:
          type: object
          required: [candidates, evaluated, rejected, elapsed_ms]
          properties:
            candidates: { type: integer, minimum: 0 }
            evaluated: { type: integer, minimum: 0 }
            rejected:
              type: object
              additionalProperties: { type: integer, minimum: 0 }
            elapsed_ms: { type: number, minimum: 0 }
        hint: { type: [string, 'null'] }
    Aabb:
      type: object
      required: [min, max]
      properties:
        min: { $ref: '#/components/schemas/Vec3' }
        max: { $ref: '#/components/schemas/Vec3' }
    ObjectReport:
      type: object
      required: [triangles, vertices, bbox, area, volume, com, mass, watertight, non_manifold_edges,
                 degenerate_removed, duplicates_merged, flipped, units, warnings]
      properties:
        triangles: { type: integer, minimum: 0 }
        vertices: { type: integer, minimum: 0 }
        bbox:
          oneOf:
            - { $ref: '#/components/schemas/Aabb' }
            - { type: 'null' }
        area: { $ref: '#/components/schemas/NullableNumber' }
        volume: { $ref: '#/components/schemas/NullableNumber' }
        com: { $ref: '#/components/schemas/NullableVec3' }
        mass: { $ref: '#/components/schemas/NullableNumber' }
        watertight: { type: boolean }
        non_manifold_edges: { type: integer, minimum: 0 }
        degenerate_removed: { type: integer, minimum: 0 }
        duplicates_merged: { type: integer, minimum: 0 }
        flipped: { type: boolean, description: The mesh was inside out and has been flipped. }
        units: { type: string, enum: [m, cm, mm, in] }
        warnings:
          type: array
          items: { type: string }
    ObjectSummary:
      type: object
      required: [id, name, builtin, triangles, mass, com]
      properties:
        id: { type: string }
        name: { type: string }
        builtin: { type: boolean }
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
      type: object
      required: [id, name, report]
      properties:
        id: { type: string }
        name: { type: string }
        report: { $ref: '#/components/schemas/ObjectReport' }
    Deleted:
      type: object
      required: [id, deleted]
      properties:
        id: { type: string }
        deleted: { type: boolean, const: true }
