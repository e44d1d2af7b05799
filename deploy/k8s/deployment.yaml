# connctl replicas: stateless (a law's state travels in each request), so
# any pod answers the next step. Probes stay open without tokens.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: connctl
  labels: {app: connctl}
spec:
  replicas: 3
  selector:
    matchLabels: {app: connctl}
  template:
    metadata:
      labels: {app: connctl}
    spec:
      # Longer than CONNCTL_DRAIN_MS + the longest request (10 s budget).
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: connctl
          image: connctl:latest
          args: ["serve"]
          ports:
            - {name: http, containerPort: 8080}
          env:
            - {name: CONNCTL_BIND, value: "0.0.0.0:8080"}
            # /readyz fails this long after SIGTERM before the listener closes:
            # longer than the readiness period, so the Service stops routing first.
            - {name: CONNCTL_DRAIN_MS, value: "5000"}
            - name: CONNCTL_TOKENS
              valueFrom:
                secretKeyRef: {name: connctl-tokens, key: tokens}
          readinessProbe:
            httpGet: {path: /readyz, port: http}
            periodSeconds: 2
            failureThreshold: 1
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 10
            failureThreshold: 3
          resources:
            # The hostile suite's largest admitted request peaks at about
            # 725 MiB with the default 768 MiB memory budget.
            requests: {cpu: "1", memory: 1Gi}
            limits: {cpu: "2", memory: 1536Mi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
