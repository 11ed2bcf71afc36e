# graspd past one machine: N stateless replicas behind one Service, sharing an
# S3-compatible bucket (objects, hands, job results) and a PostgreSQL job queue.
# README "More than one machine" walks through it; tests/api/cli.rs checks that the
# image, port, probes and variable names here are the ones the binary reads.
#
#   kubectl apply -f deploy/replicas.yaml      # after editing the Secret below
apiVersion: v1
kind: ConfigMap
metadata:
  name: graspd-config
data:
  GRASPD_STORE: s3://graspd/prod
  AWS_REGION: eu-west-1
  GRASPD_JSON_LOGS: "true"
  GRASPD_LEASE_SECS: "30"
  GRASPD_OBJECT_CACHE_BYTES: "536870912"
---
apiVersion: v1
kind: Secret
metadata:
  name: graspd-secrets
type: Opaque
stringData:
  GRASPD_QUEUE: postgres://graspd:change-me@postgres.default.svc:5432/graspd
  GRASPD_TOKEN: change-me
  AWS_ACCESS_KEY_ID: change-me
  AWS_SECRET_ACCESS_KEY: change-me
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: graspd
spec:
  replicas: 3
  selector:
    matchLabels: {app: graspd}
  template:
    metadata:
      labels: {app: graspd}
    spec:
      # Shutdown hands leases back; in-flight requests get GRASPD_SHUTDOWN_GRACE_MS.
      terminationGracePeriodSeconds: 30
      containers:
        - name: graspd
          image: graspd:latest
          args: ["serve"]
          ports:
            - {name: http, containerPort: 8080}
          env:
            - name: GRASPD_ADDR
              value: 0.0.0.0:8080
            # The pod's name: unique per replica, in leases and in each result.
            - name: GRASPD_REPLICA
              valueFrom:
                fieldRef: {fieldPath: metadata.name}
          envFrom:
            - configMapRef: {name: graspd-config}
            - secretRef: {name: graspd-secrets}
          # Alive: the process answers. Ready: and its store and queue answer too.
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 10
            failureThreshold: 3
          readinessProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 2
            failureThreshold: 2
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {memory: 2Gi}
---
apiVersion: v1
kind: Service
metadata:
  name: graspd
spec:
  selector: {app: graspd}
  ports:
    - {name: http, port: 80, targetPort: http}
