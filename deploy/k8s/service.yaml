apiVersion: v1
kind: Service
metadata:
  name: connctl
spec:
  selector: {app: connctl}
  ports:
    - {name: http, port: 80, targetPort: http}
