# One replica serves a core's worth of steps (docs/scaling.md): scale on CPU.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: connctl
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: connctl}
  minReplicas: 2
  maxReplicas: 20
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
