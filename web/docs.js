// The API reference at /docs: Swagger UI renders /openapi.json, grouped by tag. The token the
// page asked for (if any) goes with every request, the document's own fetch included; no
// validator badge (it would call a service elsewhere).
/* global SwaggerUIBundle */
'use strict';

SwaggerUIBundle({
  url: '/openapi.json',
  dom_id: '#reference',
  validatorUrl: null,
  deepLinking: true,
  requestInterceptor: (request) => {
    const token = sessionStorage.getItem('subfdc-token');
    if (token) request.headers.Authorization = `Bearer ${token}`;
    return request;
  },
});
