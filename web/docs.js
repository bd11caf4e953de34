// The API reference at /docs: Swagger UI renders /openapi.json, grouped by tag, with "Try it out"
// aimed at this server (the document names the default address; the page may be served from
// another). The token the page asked for (if any) goes with every request; no validator badge
// (it would call a service elsewhere).
/* global SwaggerUIBundle */
'use strict';

(async () => {
  const token = sessionStorage.getItem('subfdc-token');
  const headers = token ? { Authorization: `Bearer ${token}` } : {};
  const spec = await (await fetch('/openapi.json', { headers })).json();
  spec.servers = [{ url: location.origin, description: 'this server' }];
  SwaggerUIBundle({
    spec,
    dom_id: '#reference',
    validatorUrl: null,
    deepLinking: true,
    // Tags collapsed and the schema list hidden: the document's 50 schemas take seconds to draw,
    // and each operation shows its own.
    docExpansion: 'none',
    defaultModelsExpandDepth: -1,
    requestInterceptor: (request) => {
      if (token) request.headers.Authorization = `Bearer ${token}`;
      return request;
    },
  });
})();
